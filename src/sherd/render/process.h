#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sherd/base/shell_quote.h"

namespace sherd {

//! A child process in its own process group, with pipes to its standard streams.
struct Child {
  pid_t pid = -1;
  int in_fd = -1;   //!< write end of its stdin, or -1
  int out_fd = -1;  //!< read end of its stdout (and stderr unless separate), or -1
  int err_fd = -1;  //!< read end of its stderr when separate, or -1
};

//! How spawn_child connects the child's streams.
struct SpawnOptions {
  bool pipe_stdin = false;       //!< else stdin is /dev/null
  bool separate_stderr = false;  //!< else stderr goes to out_fd too
};

//! Starts argv (argv[0] absolute, or looked up on PATH) as the leader of a new
//! process group, with default signal dispositions and the environment less
//! NODE_EXTRA_CA_CERTS (see process.cpp); throws EngineError.
Child spawn_child(const std::vector<std::string>& argv, const SpawnOptions& opt = {});

//! SIGKILLs the child's whole process group, reaps the child, closes its pipes.
void kill_child(Child& child);

//! Closes whatever pipes of the child are still open.
void close_pipes(Child& child);

//! Reads what is available on a non-blocking fd into out; false at end of file.
bool read_available(int fd, std::string& out);

//! What a finished short-lived command printed and how it ended.
struct CaptureResult {
  int exit_code = -1;  //!< exit status, or -1 if killed by a signal or timed out
  int signal = 0;      //!< the signal that killed it, or 0
  bool timed_out = false;
  std::string output;  //!< stdout and stderr, interleaved
};

//! Runs argv to completion (killed after timeout_s), capturing its output.
CaptureResult run_capture(const std::vector<std::string>& argv, double timeout_s);

//! The absolute path of an executable `name` on $PATH, if there is one.
std::optional<std::filesystem::path> find_on_path(const std::string& name);

//! argv as one shell command line.
std::string command_line(const std::vector<std::string>& argv);

//! "exit code 3" / "killed by SIGSEGV (Segmentation fault)" for a wait status.
std::string describe_wait_status(int status);

}  // namespace sherd
