#pragma once

#include <signal.h>

namespace sherd {

//! While alive: SIGINT and SIGTERM wake a pipe instead of ending the process,
//! and SIGPIPE is ignored; the previous handlers come back on destruction.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  //! Poll this fd for POLLIN to wake up on a signal.
  int fd() const { return fds_[0]; }
  //! True once a signal has arrived (drains the pipe).
  bool stopped();

 private:
  int fds_[2] = {-1, -1};
  bool stopped_ = false;
  struct sigaction old_int_ {
  }, old_term_{}, old_pipe_{};
};

}  // namespace sherd
