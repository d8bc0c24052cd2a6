#include "sherd/render/process.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sherd/base/errors.h"
#include "sherd/base/shell_quote.h"

extern char** environ;

namespace sherd {
namespace {

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

struct Pipe {
  int read = -1;
  int write = -1;
};

Pipe make_pipe() {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw EngineError(fmt::format("cannot create a pipe: {}", std::strerror(errno)));
  return {fds[0], fds[1]};
}

void set_nonblocking(int fd) { ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK); }

// The children are OpenSCAD engines, some under Node. Node reads and parses
// every certificate named by NODE_EXTRA_CA_CERTS when it starts (about 40 ms
// of each start on these machines, where the variable names the system's
// whole bundle); an engine opens no TLS connection, so its children go without.
std::vector<char*> child_environment() {
  std::vector<char*> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "NODE_EXTRA_CA_CERTS=", 20) != 0) env.push_back(*e);
  env.push_back(nullptr);
  return env;
}

// The engines die with sherd, even when it is killed (SIGKILL): started
// through util-linux's setpriv with a parent-death signal. (posix_spawn cannot
// set one; the signal follows the thread that starts the child, so threads
// that start long-lived children outlive them.) A program that is not there is
// started directly, so its error stays "cannot start ...".
std::vector<std::string> with_parent_death_signal(const std::vector<std::string>& argv) {
  static const std::optional<std::filesystem::path> setpriv = [] {
    if (::access("/usr/bin/setpriv", X_OK) == 0)
      return std::optional(std::filesystem::path("/usr/bin/setpriv"));
    return find_on_path("setpriv");
  }();
  if (!setpriv) return argv;
  const bool there = argv[0].find('/') != std::string::npos ? ::access(argv[0].c_str(), X_OK) == 0
                                                            : find_on_path(argv[0]).has_value();
  if (!there) return argv;
  std::vector<std::string> out = {setpriv->string(), "--pdeathsig", "KILL", "--"};
  out.insert(out.end(), argv.begin(), argv.end());
  return out;
}

}  // namespace

Child spawn_child(const std::vector<std::string>& argv, const SpawnOptions& opt) {
  if (argv.empty()) throw EngineError("cannot start an engine: empty command line");
  Pipe in;
  if (opt.pipe_stdin) in = make_pipe();
  Pipe out = make_pipe();
  Pipe err;
  if (opt.separate_stderr) err = make_pipe();

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (opt.pipe_stdin)
    posix_spawn_file_actions_adddup2(&actions, in.read, 0);
  else
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out.write, 1);
  posix_spawn_file_actions_adddup2(&actions, opt.separate_stderr ? err.write : out.write, 2);

  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  sigset_t defaults;
  sigemptyset(&defaults);
  for (int s : {SIGINT, SIGTERM, SIGPIPE, SIGHUP, SIGQUIT}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

  const std::vector<std::string> run = with_parent_death_signal(argv);
  std::vector<char*> args;
  for (const auto& a : run) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<char*> env = child_environment();
  pid_t pid = -1;
  int rc = run[0].find('/') != std::string::npos
               ? ::posix_spawn(&pid, run[0].c_str(), &actions, &attr, args.data(), env.data())
               : ::posix_spawnp(&pid, run[0].c_str(), &actions, &attr, args.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);

  close_fd(in.read);
  close_fd(out.write);
  close_fd(err.write);
  if (rc != 0) {
    close_fd(in.write);
    close_fd(out.read);
    close_fd(err.read);
    throw EngineError(fmt::format("cannot start {}: {}", argv[0], std::strerror(rc)));
  }
  Child child{pid, in.write, out.read, err.read};
  set_nonblocking(child.out_fd);
  if (child.err_fd >= 0) set_nonblocking(child.err_fd);
  return child;
}

void close_pipes(Child& child) {
  close_fd(child.in_fd);
  close_fd(child.out_fd);
  close_fd(child.err_fd);
}

void kill_child(Child& child) {
  if (child.pid > 0) {
    ::kill(-child.pid, SIGKILL);
    int status = 0;
    while (::waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
    }
    child.pid = -1;
  }
  close_pipes(child);
}

bool read_available(int fd, std::string& out) {
  char buf[65536];
  for (;;) {
    ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      out.append(buf, static_cast<size_t>(n));
      continue;
    }
    if (n == 0) return false;
    if (errno == EINTR) continue;
    return errno == EAGAIN || errno == EWOULDBLOCK;
  }
}

CaptureResult run_capture(const std::vector<std::string>& argv, double timeout_s) {
  using Clock = std::chrono::steady_clock;
  CaptureResult result;
  Child child = spawn_child(argv);
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  bool open = true;
  while (open) {
    auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) {
      result.timed_out = true;
      kill_child(child);
      return result;
    }
    pollfd p{child.out_fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left)) > 0)
      open = read_available(child.out_fd, result.output);
  }
  // The pipe closed: the child is exiting (any lingering descendants are killed with its group).
  int status = 0;
  while (::waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
  }
  ::kill(-child.pid, SIGKILL);
  child.pid = -1;
  close_pipes(child);
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

std::optional<std::filesystem::path> find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path || name.empty()) return std::nullopt;
  std::string_view rest(path);
  while (true) {
    auto colon = rest.find(':');
    std::string_view dir = rest.substr(0, colon);
    std::filesystem::path candidate =
        std::filesystem::path(dir.empty() ? std::string_view(".") : dir) / name;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0)
      return std::filesystem::absolute(candidate);
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return std::nullopt;
}

std::string command_line(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    if (!out.empty()) out += ' ';
    out += shell_quote(a);
  }
  return out;
}

std::string describe_wait_status(int status) {
  if (WIFEXITED(status)) return fmt::format("exit code {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    int sig = WTERMSIG(status);
    const char* abbrev = ::sigabbrev_np(sig);
    return fmt::format("killed by SIG{} ({})", abbrev ? abbrev : std::to_string(sig),
                       ::strsignal(sig));
  }
  return fmt::format("ended with wait status {}", status);
}

}  // namespace sherd
