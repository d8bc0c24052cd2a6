#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "sherd/batch/collection.h"

namespace sherd {

class StopSignals;

//! How one puzzle of a batch ended, as ROOT/batch/status/NAME.json records it.
struct PuzzleRun {
  std::string status;  //!< "ok", "failed" or "interrupted"
  int exit_code = 0;   //!< of `sherd build`, or -1 when a signal ended it
  std::string reason;  //!< one line: why it failed ("" when ok)
  double seconds = 0;
};

//! How run_puzzle runs `sherd build`.
struct PuzzleRunOptions {
  std::filesystem::path sherd;  //!< this executable
  int jobs = 0;                 //!< render.jobs for the build (-j); 0 = its configuration's
  StopSignals* stop = nullptr;  //!< a signal here stops the build (SIGINT to it) and the run
  std::function<void(const std::string&)> on_line;  //!< each line the build prints
};

//! Runs `sherd build` on the puzzle's configuration (ROOT/batch/configs/NAME.json) as a
//! child process, its output in ROOT/batch/logs/NAME.log, and records the outcome in
//! ROOT/batch/status/NAME.json ("running" while it runs). Never throws for a failed
//! build: that is the status.
PuzzleRun run_puzzle(const BatchPuzzle& p, const BatchLayout& layout, const PuzzleRunOptions& opt);

//! The one-line reason a build failed, from its exit code, its log and its manifest.
std::string failure_reason(int exit_code, const std::string& log,
                           const std::filesystem::path& manifest);

//! This executable's absolute path (/proc/self/exe), for the children and Slurm's tasks.
std::filesystem::path self_executable();

}  // namespace sherd
