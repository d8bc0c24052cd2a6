#pragma once

#include <signal.h>

#include "sherd/base/cancel.h"

namespace sherd {

//! While alive: SIGINT and SIGTERM wake a pipe instead of ending the process,
//! and SIGPIPE is ignored; the previous handlers come back on destruction.
//! Once the run's cancellation token is installed (cancel.h), it stands for it.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  //! Poll this fd for POLLIN to wake up on a signal.
  int fd() const { return global_ ? cancel::fd() : fds_[0]; }
  //! True once a signal has arrived (drains the pipe).
  bool stopped();

 private:
  int fds_[2] = {-1, -1};
  bool stopped_ = false, global_ = false;
  struct sigaction old_int_ {
  }, old_term_{}, old_pipe_{};
};

}  // namespace sherd
