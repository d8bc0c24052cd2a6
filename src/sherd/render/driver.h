#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "sherd/render/engine.h"
#include "sherd/render/worker_pool.h"

namespace sherd {

//! One OpenSCAD run: scad → output (the output's extension picks the format).
struct RenderJob {
  std::string name;  //!< e.g. "piece_03"; also the log's file name
  std::filesystem::path scad;
  std::filesystem::path output;
  std::vector<std::filesystem::path> inputs;  //!< files the output depends on besides scad
  double memory_gb = 0;                       //!< peak memory estimate, 0 = unknown
  //! Relative amount of work (e.g. the bytes it imports); costlier jobs start
  //! first, so that no long job is left running alone at the end.
  double cost = 0;
};

//! How one job ended.
enum class JobStatus { Rendered, UpToDate, Failed, TimedOut, Cancelled };

//! The outcome of one job; render_jobs returns one per job, in job order.
struct JobResult {
  std::string name;
  JobStatus status = JobStatus::Failed;
  double seconds = 0;         //!< wall time of the render (0 if not run)
  int exit_code = 0;          //!< the engine's exit code, or -1 if killed
  std::string message;        //!< one line: why it failed
  std::filesystem::path log;  //!< the job's log file, if one was written
};

//! Knobs of render_jobs.
struct RenderOptions {
  int jobs = 0;                   //!< parallel jobs; 0 = number of cores
  double timeout_s = 900;         //!< per job; <= 0 = none
  std::filesystem::path log_dir;  //!< NAME.log per job; empty = no logs
  bool force = false;             //!< render even what is up to date
  double memory_budget_gb = 0;    //!< bound on the sum of running memory_gb; 0 = 75% of RAM
  std::function<void(const std::string&)> on_line;  //!< plain progress lines instead of stderr
  //! Workers to use before starting new ones, and to keep idle ones for the
  //! next call; null = workers live for this call only.
  WorkerPool* pool = nullptr;
};

//! Runs the jobs in parallel with the engine and returns a status per job;
//! never throws for a failing job. SIGINT/SIGTERM during the call stop the
//! children and mark unfinished jobs Cancelled. One call at a time per process
//! (it owns the SIGINT/SIGTERM handlers while it runs).
std::vector<JobResult> render_jobs(const Engine& engine, const std::vector<RenderJob>& jobs,
                                   const RenderOptions& opt = {});

//! "12 rendered, 3 up to date, 1 failed" followed by one line per failed job.
std::string summary(const std::vector<JobResult>& results);

//! True if every result is Rendered or UpToDate.
bool all_ok(const std::vector<JobResult>& results);

//! "rendered", "up to date", "failed", "timed out", "cancelled".
std::string to_string(JobStatus status);

//! Where the engine writes before the driver renames: NAME.tmp.stl beside NAME.stl.
std::filesystem::path temp_output(const std::filesystem::path& output);

//! True if output exists, is not empty and is not older than scad or any input.
bool up_to_date(const RenderJob& job);

}  // namespace sherd
