#include "sherd/render/stop_signals.h"

#include <fcntl.h>
#include <unistd.h>

#include "sherd/base/cancel.h"
#include "sherd/base/errors.h"

namespace sherd {
namespace {

// The write end of the live StopSignals' pipe (one at a time per process).
int g_wake_fd = -1;

void on_stop_signal(int) {
  if (g_wake_fd >= 0) {
    char c = 1;
    [[maybe_unused]] auto n = ::write(g_wake_fd, &c, 1);
  }
}

}  // namespace

StopSignals::StopSignals() {
  if (cancel::installed()) {  // the run's token owns the handlers
    global_ = true;
    return;
  }
  if (::pipe2(fds_, O_CLOEXEC | O_NONBLOCK) != 0)
    throw EngineError("cannot create a pipe for signal handling");
  g_wake_fd = fds_[1];
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, &old_int_);
  ::sigaction(SIGTERM, &sa, &old_term_);
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;  // a worker that died must not kill us when we write its stdin
  ::sigaction(SIGPIPE, &ignore, &old_pipe_);
}

StopSignals::~StopSignals() {
  if (global_) return;
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
  ::sigaction(SIGPIPE, &old_pipe_, nullptr);
  g_wake_fd = -1;
  ::close(fds_[0]);
  ::close(fds_[1]);
}

bool StopSignals::stopped() {
  if (global_) return stopped_ = cancel::requested();
  char drain[16];
  if (::read(fds_[0], drain, sizeof drain) > 0) stopped_ = true;
  return stopped_;
}

}  // namespace sherd
