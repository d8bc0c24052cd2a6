#include "sherd/render/driver.h"

#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <deque>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "sherd/base/cancel.h"
#include "sherd/base/errors.h"
#include "sherd/render/job_files.h"
#include "sherd/render/process.h"
#include "sherd/render/progress.h"
#include "sherd/render/stop_signals.h"

namespace sherd {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Whether a failed job ran out of disk: the engine said so (ENOSPC; the wasm
// engine's own message is then only "Status: NoError"), or the folder it
// writes to has almost no room left (checked before its temporary file goes).
bool disk_full(const fs::path& dir, const std::string& engine_output) {
  if (engine_output.find("ENOSPC") != std::string::npos ||
      engine_output.find("No space left on device") != std::string::npos)
    return true;
  std::error_code ec;
  const fs::space_info room = fs::space(dir.empty() ? fs::path(".") : dir, ec);
  return !ec && room.available < (1u << 20);
}

// --- one parallel slot: a native child per job, or a long-lived worker -------

struct Slot {
  Child child;
  int job = -1;  // index into jobs, -1 = idle
  Clock::time_point started, deadline;
  std::string command;
  std::string output;    // what the engine printed for this job
  std::string line_buf;  // worker stdout up to the next newline
  bool busy() const { return job >= 0; }
};

// Waits for a child whose output closed; kills its group if it lingers.
int reap(Child& child) {
  int status = 0;
  for (int i = 0; i < 40; ++i) {
    pid_t r = ::waitpid(child.pid, &status, WNOHANG);
    if (r == child.pid) {
      ::kill(-child.pid, SIGKILL);  // descendants that outlive the engine
      child.pid = -1;
      close_pipes(child);
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  ::kill(-child.pid, SIGKILL);
  while (::waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
  }
  child.pid = -1;
  close_pipes(child);
  return status;
}

double physical_memory_gb() {
  double pages = static_cast<double>(::sysconf(_SC_PHYS_PAGES));
  double page = static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  return pages * page / (1024.0 * 1024.0 * 1024.0);
}

class Batch {
 public:
  Batch(const Engine& engine, const std::vector<RenderJob>& jobs, const RenderOptions& opt)
      : engine_(engine), jobs_(jobs), opt_(opt), results_(jobs.size()), retried_(jobs.size()) {}

  std::vector<JobResult> run();

 private:
  void start(Slot& slot, int job);
  void start_worker_job(Slot& slot, const RenderJob& job, const fs::path& temp);
  void service(Slot& slot);
  void finish(Slot& slot, JobStatus status, int wait_status, std::string why);
  void write_log(const Slot& slot, JobResult& r);
  bool fits(int job) const;

  const Engine& engine_;
  const std::vector<RenderJob>& jobs_;
  const RenderOptions& opt_;
  std::vector<JobResult> results_;
  std::vector<Slot> slots_;
  std::deque<int> queue_;
  std::vector<std::string> retried_;  // per job: why its first attempt was retried, or ""
  double running_gb_ = 0;
  double budget_gb_ = 0;
  std::unique_ptr<Progress> progress_;
};

bool Batch::fits(int job) const {
  bool idle = std::none_of(slots_.begin(), slots_.end(), [](const Slot& s) { return s.busy(); });
  return idle || running_gb_ + jobs_[static_cast<size_t>(job)].memory_gb <= budget_gb_;
}

void Batch::start(Slot& slot, int job) {
  const RenderJob& j = jobs_[static_cast<size_t>(job)];
  const fs::path temp = temp_output(fs::absolute(j.output));
  remove_temp_files(temp);
  slot.job = job;
  slot.output.clear();
  slot.line_buf.clear();
  slot.started = Clock::now();
  slot.deadline = opt_.timeout_s > 0
                      ? slot.started + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(opt_.timeout_s))
                      : Clock::time_point::max();
  running_gb_ += j.memory_gb;
  std::error_code ec;
  fs::create_directories(temp.parent_path(), ec);
  try {
    if (!engine_.worker_argv.empty()) return start_worker_job(slot, j, temp);
    auto argv = engine_.argv_prefix;
    argv.insert(argv.end(), {"-o", temp.string(), fs::absolute(j.scad).string()});
    slot.command = command_line(argv);
    slot.child = spawn_child(argv);
  } catch (const EngineError& e) {
    finish(slot, JobStatus::Failed, -1, e.what());
  }
}

void Batch::start_worker_job(Slot& slot, const RenderJob& j, const fs::path& temp) {
  auto args = engine_.worker_flags;
  args.insert(args.end(), {"-o", temp.string(), fs::absolute(j.scad).string()});
  slot.command = command_line(engine_.argv_prefix) + " " +
                 command_line({"-o", temp.string(), args.back()}) +
                 "   # via worker: " + command_line(engine_.worker_argv);
  nlohmann::json line = {
      {"id", slot.job}, {"args", args}, {"cwd", fs::absolute(j.scad).parent_path().string()}};
  const std::string text = line.dump() + "\n";
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (slot.child.pid < 0 && opt_.pool && attempt == 0) slot.child = opt_.pool->take(engine_);
    if (slot.child.pid < 0)
      slot.child = spawn_child(engine_.worker_argv, {.pipe_stdin = true, .separate_stderr = true});
    size_t off = 0;
    while (off < text.size()) {
      ssize_t n = ::write(slot.child.in_fd, text.data() + off, text.size() - off);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      off += static_cast<size_t>(n);
    }
    if (off == text.size()) return;
    kill_child(slot.child);  // the worker had died while idle: replace it once
  }
  throw EngineError(
      fmt::format("cannot send a job to the engine worker {}", command_line(engine_.worker_argv)));
}

// Reads what the slot's child printed and ends the job if the child is done.
void Batch::service(Slot& slot) {
  Child& c = slot.child;
  const bool worker = !engine_.worker_argv.empty();
  if (!worker) {
    bool open = read_available(c.out_fd, slot.output);
    int status = 0;
    pid_t r = open ? ::waitpid(c.pid, &status, WNOHANG) : 0;
    if (!open) status = reap(c);
    if (!open || r == c.pid) {
      if (open) {
        read_available(c.out_fd, slot.output);
        ::kill(-c.pid, SIGKILL);
        c.pid = -1;
        close_pipes(c);
      }
      finish(slot, JobStatus::Rendered, status, "");
    }
    return;
  }
  if (c.err_fd >= 0 && !read_available(c.err_fd, slot.output)) {
    ::close(c.err_fd);
    c.err_fd = -1;
  }
  bool open = read_available(c.out_fd, slot.line_buf);
  for (auto nl = slot.line_buf.find('\n'); nl != std::string::npos; nl = slot.line_buf.find('\n')) {
    std::string line = slot.line_buf.substr(0, nl);
    slot.line_buf.erase(0, nl + 1);
    auto reply = nlohmann::json::parse(line, nullptr, false);
    if (reply.is_discarded() || !reply.is_object() || reply.value("id", -2) != slot.job) {
      slot.output += "sherd: unexpected line from the engine worker: " + line + "\n";
      continue;
    }
    slot.output += reply.value("stdout", std::string()) + reply.value("stderr", std::string());
    int code = reply.value("code", 1);
    finish(slot, JobStatus::Rendered, (code & 0xff) << 8,
           "");  // as a wait status: exited with code
    return;
  }
  if (!open) {
    int status = reap(c);
    const std::string why = "the engine worker died (" + describe_wait_status(status) + ")";
    std::string& note = retried_[static_cast<size_t>(slot.job)];
    if (note.empty()) {
      // The worker may have been dying before this job reached it (a crash
      // right after its previous reply): once more, on a fresh worker, first.
      note = "# first attempt: " + why + "; tried again on a fresh worker\n" + slot.output;
      running_gb_ -= jobs_[static_cast<size_t>(slot.job)].memory_gb;
      remove_temp_files(temp_output(fs::absolute(jobs_[static_cast<size_t>(slot.job)].output)));
      queue_.push_front(slot.job);
      slot.job = -1;
      return;
    }
    finish(slot, JobStatus::Failed, status, why);
  }
}

// Ends slot's job: status is Rendered if the engine ended on its own (checked
// here), else the reason it was stopped.
void Batch::finish(Slot& slot, JobStatus status, int wait_status, std::string why) {
  const RenderJob& j = jobs_[static_cast<size_t>(slot.job)];
  JobResult& r = results_[static_cast<size_t>(slot.job)];
  const fs::path temp = temp_output(fs::absolute(j.output));
  if (status == JobStatus::TimedOut || status == JobStatus::Cancelled) kill_child(slot.child);
  r.seconds = std::chrono::duration<double>(Clock::now() - slot.started).count();
  r.exit_code = wait_status >= 0 && WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1;
  r.status = status;
  if (status == JobStatus::Rendered) {
    if (r.exit_code != 0) {
      r.status = JobStatus::Failed;
      std::string line = failure_line(slot.output);
      why = describe_wait_status(wait_status) + (line.empty() ? "" : ": " + line);
    } else if (std::string problem = output_problem(temp); !problem.empty()) {
      r.status = JobStatus::Failed;
      why = problem + " (exit code 0)";
    } else {
      std::error_code ec;
      {
        std::lock_guard renamed(cancel::file_mutex());  // none after a stopped run's cleanup
        fs::rename(temp, j.output, ec);
      }
      if (ec) {
        r.status = JobStatus::Failed;
        why = fmt::format("cannot rename {} to {}: {}", temp.string(), j.output.string(),
                          ec.message());
      }
    }
  }
  if (r.status == JobStatus::Failed && disk_full(j.output.parent_path(), slot.output))
    // The engine's own words add nothing (the wasm engine's are "Status: NoError").
    why = fmt::format("disk full while writing {}; free space on {} and run again",
                      j.output.filename().string(), fs::absolute(j.output.parent_path()).string());
  r.message = r.status == JobStatus::Rendered ? "" : why;
  remove_temp_files(temp);
  write_log(slot, r);
  running_gb_ -= j.memory_gb;
  if (r.status == JobStatus::Rendered)
    progress_->finished(fmt::format("{} rendered in {:.1f} s", r.name, r.seconds));
  else if (r.status != JobStatus::Cancelled)
    progress_->finished(fmt::format("{} {}: {}{}", r.name, to_string(r.status), r.message,
                                    r.log.empty() ? "" : " (log: " + r.log.string() + ")"));
  slot.job = -1;
}

void Batch::write_log(const Slot& slot, JobResult& r) {
  if (opt_.log_dir.empty()) return;
  std::error_code ec;
  fs::create_directories(opt_.log_dir, ec);
  r.log = opt_.log_dir / (r.name + ".log");
  std::ofstream log(r.log);
  log << "# job: " << r.name << "\n# engine: " << engine_.name() << "\n# command: " << slot.command
      << "\n"
      << retried_[static_cast<size_t>(slot.job)] << slot.output
      << (slot.output.empty() || slot.output.back() == '\n' ? "" : "\n")
      << fmt::format("# result: {} after {:.2f} s", to_string(r.status), r.seconds)
      << (r.message.empty() ? "" : ": " + r.message) << "\n";
  if (!log) r.log.clear();
}

std::vector<JobResult> Batch::run() {
  for (size_t i = 0; i < jobs_.size(); ++i) {
    results_[i].name = jobs_[i].name;
    if (!opt_.force && up_to_date(jobs_[i]))
      results_[i].status = JobStatus::UpToDate;
    else
      queue_.push_back(static_cast<int>(i));
  }
  std::stable_sort(queue_.begin(), queue_.end(), [&](int a, int b) {
    return jobs_[static_cast<size_t>(a)].cost > jobs_[static_cast<size_t>(b)].cost;
  });
  int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int parallel = std::clamp(opt_.jobs > 0 ? opt_.jobs : cores, 1,
                            std::max<int>(1, static_cast<int>(queue_.size())));
  budget_gb_ = opt_.memory_budget_gb > 0 ? opt_.memory_budget_gb : 0.75 * physical_memory_gb();
  progress_ = std::make_unique<Progress>(static_cast<int>(queue_.size()), opt_.on_line);
  if (queue_.empty()) {
    if (!jobs_.empty())
      progress_->note(fmt::format("render: all {} output(s) up to date", jobs_.size()));
    return results_;
  }
  progress_->note(fmt::format(
      "render: {} job(s) with {}, {} at a time{}", queue_.size(), engine_.name(), parallel,
      queue_.size() < jobs_.size() ? fmt::format(" ({} up to date)", jobs_.size() - queue_.size())
                                   : ""));
  slots_.resize(static_cast<size_t>(parallel));
  StopSignals signals;
  bool cancelled = false;
  while (!cancelled) {
    for (Slot& s : slots_) {
      if (s.busy()) continue;
      auto it = std::find_if(queue_.begin(), queue_.end(), [&](int j) { return fits(j); });
      if (it == queue_.end()) break;
      int job = *it;
      queue_.erase(it);
      start(s, job);
    }
    if (std::none_of(slots_.begin(), slots_.end(), [](const Slot& s) { return s.busy(); })) break;

    std::vector<pollfd> fds{{signals.fd(), POLLIN, 0}};
    auto wake = Clock::now() + std::chrono::milliseconds(100);
    for (const Slot& s : slots_) {
      if (!s.busy()) continue;
      for (int fd : {s.child.out_fd, s.child.err_fd})
        if (fd >= 0) fds.push_back({fd, POLLIN, 0});
      wake = std::min(wake, s.deadline);
    }
    auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(wake - Clock::now()).count();
    ::poll(fds.data(), fds.size(), static_cast<int>(std::max<long>(0, ms)));
    cancelled = signals.stopped();

    std::vector<std::string> running;
    for (Slot& s : slots_) {
      if (!s.busy()) continue;
      if (!cancelled) service(s);
      if (s.busy() && Clock::now() >= s.deadline)
        finish(s, JobStatus::TimedOut, -1,
               fmt::format("timed out after {:g} s (the engine was killed)", opt_.timeout_s));
      if (s.busy()) running.push_back(jobs_[static_cast<size_t>(s.job)].name);
    }
    progress_->tick(running);
  }
  for (Slot& s : slots_) {
    if (s.busy()) finish(s, JobStatus::Cancelled, -1, "cancelled by a signal while rendering");
    if (opt_.pool && s.child.pid > 0 && !cancelled)
      opt_.pool->give_back(engine_, s.child);  // idle workers
    else
      kill_child(s.child);
  }
  for (int j : queue_) {
    results_[static_cast<size_t>(j)].status = JobStatus::Cancelled;
    results_[static_cast<size_t>(j)].message = "cancelled before it started";
  }
  if (cancelled)
    progress_->note("render: cancelled; finished outputs kept, unfinished ones removed");
  return results_;
}

}  // namespace

fs::path temp_output(const fs::path& output) {
  return output.parent_path() / (output.stem().string() + ".tmp" + output.extension().string());
}

bool up_to_date(const RenderJob& job) {
  std::error_code ec;
  if (fs::file_size(job.output, ec) == 0 || ec) return false;
  auto out_time = fs::last_write_time(job.output, ec);
  if (ec) return false;
  auto newer = [&](const fs::path& p) {
    std::error_code e;
    auto t = fs::last_write_time(p, e);
    return e || t > out_time;  // a missing input is never older than the output
  };
  if (newer(job.scad)) return false;
  return std::none_of(job.inputs.begin(), job.inputs.end(), newer);
}

std::vector<JobResult> render_jobs(const Engine& engine, const std::vector<RenderJob>& jobs,
                                   const RenderOptions& opt) {
  return Batch(engine, jobs, opt).run();
}

std::string to_string(JobStatus status) {
  switch (status) {
    case JobStatus::Rendered:
      return "rendered";
    case JobStatus::UpToDate:
      return "up to date";
    case JobStatus::Failed:
      return "failed";
    case JobStatus::TimedOut:
      return "timed out";
    case JobStatus::Cancelled:
      return "cancelled";
  }
  return "unknown";
}

bool all_ok(const std::vector<JobResult>& results) {
  return std::all_of(results.begin(), results.end(), [](const JobResult& r) {
    return r.status == JobStatus::Rendered || r.status == JobStatus::UpToDate;
  });
}

std::string summary(const std::vector<JobResult>& results) {
  std::string counts;
  for (JobStatus s : {JobStatus::Rendered, JobStatus::UpToDate, JobStatus::Failed,
                      JobStatus::TimedOut, JobStatus::Cancelled}) {
    auto n = std::count_if(results.begin(), results.end(),
                           [&](const JobResult& r) { return r.status == s; });
    if (n > 0) counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, to_string(s));
  }
  std::string out = counts.empty() ? "nothing to render" : counts;
  for (const auto& r : results) {
    if (r.status == JobStatus::Rendered || r.status == JobStatus::UpToDate) continue;
    out += fmt::format("\n  {}: {}: {}{}", r.name, to_string(r.status), r.message,
                       r.log.empty() ? "" : " (log: " + r.log.string() + ")");
  }
  return out;
}

}  // namespace sherd
