#include "sherd/batch/slurm.h"

#include <fmt/format.h>
#include <poll.h>
#include <sched.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <set>

#include "sherd/base/errors.h"
#include "sherd/base/shell_quote.h"
#include "sherd/batch/index.h"
#include "sherd/render/process.h"
#include "sherd/render/progress.h"
#include "sherd/render/stop_signals.h"
#include "sherd/scad/emit.h"

namespace sherd {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string first_line(const std::string& s) {
  std::string t = trimmed(s);
  const auto nl = t.find('\n');
  return nl == std::string::npos ? t : t.substr(0, nl);
}

fs::path slurm_program(const char* name) {
  auto p = find_on_path(name);
  if (!p)
    throw EngineError(fmt::format(
        "{} is not on PATH: `sherd batch --slurm` needs Slurm's client commands (Debian: "
        "slurm-client); run it on a login node of the cluster, or leave --slurm out to run here",
        name));
  return *p;
}

// sbatch --parsable prints "ID" or "ID;cluster".
std::string submit(std::vector<std::string> argv, const char* what) {
  CaptureResult r = run_capture(argv, 120);
  const std::string out = trimmed(r.output);
  const std::string id = first_line(out).substr(0, first_line(out).find(';'));
  if (r.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw EngineError(fmt::format(
        "sbatch refused the {}: {}; check the --sbatch options and "
        "`sinfo` (command: {})",
        what, r.timed_out ? "no answer in 120 s" : first_line(out), command_line(argv)));
  return id;
}

json read_or_null(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return nullptr;
  json j = json::parse(in, nullptr, false);
  return j.is_discarded() ? json(nullptr) : j;
}

// "[0-3,7]" style list of task indices for --array.
std::string array_spec(const std::vector<std::size_t>& todo) {
  std::string spec;
  for (std::size_t i = 0; i < todo.size();) {
    std::size_t j = i;
    while (j + 1 < todo.size() && todo[j + 1] == todo[j] + 1) ++j;
    if (!spec.empty()) spec += ',';
    spec += j == i ? fmt::format("{}", todo[i]) : fmt::format("{}-{}", todo[i], todo[j]);
    i = j + 1;
  }
  return spec;
}

// Are the jobs still known to the controller as pending, running or completing?
// nullopt when squeue itself failed.
std::optional<bool> jobs_alive(const fs::path& squeue, const std::string& ids) {
  CaptureResult r = run_capture({squeue.string(), "-h", "-j", ids, "-o", "%i %T"}, 60);
  if (r.exit_code == 0) return !trimmed(r.output).empty();
  if (r.output.find("Invalid job id") != std::string::npos) return false;  // purged: ended
  return std::nullopt;
}

}  // namespace

std::string slurm_array_running(const BatchLayout& layout) {
  const json jobs = read_or_null(layout.slurm_dir() / "jobs.json");
  if (!jobs.is_object()) return "";
  auto squeue = find_on_path("squeue");
  if (!squeue) return "";
  const std::string array = jobs.value("array", "");
  const json& index = jobs.contains("index") ? jobs["index"] : json("");
  const std::string ids = array + "," + index.get<std::string>();
  return !array.empty() && jobs_alive(*squeue, ids).value_or(false) ? array : "";
}

int slurm_task_cpus() {
  for (const char* var : {"SLURM_CPUS_PER_TASK", "SLURM_JOB_CPUS_PER_NODE"})
    if (const char* v = std::getenv(var); v && *v) {
      const int n = std::atoi(v);  // "2" or "2(x3)"
      if (n > 0) return n;
    }
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return CPU_COUNT(&set);
  return 0;
}

void settle_unfinished(const Collection& c, const std::string& array_job) {
  for (const BatchPuzzle& p : c.puzzles) {
    json status = read_or_null(c.layout.status(p.name));
    if (!status.is_object() || status.value("status", "") != "running") continue;
    const json slurm = status.value("slurm", json::object());
    if (slurm.value("job", "") != array_job) continue;
    status["status"] = "failed";
    status["exit_code"] = -1;
    status["reason"] = fmt::format(
        "its Slurm task ended before sherd did (cancelled, time limit or node failure): see "
        "batch/slurm/{}_{}.out",
        array_job, slurm.value("task", "?"));
    status["finished"] = unix_now();
    write_text_atomic(c.layout.status(p.name), status.dump(2) + "\n");
  }
}

int submit_to_slurm(const Collection& c, const std::vector<std::size_t>& todo,
                    const fs::path& sherd, const SlurmOptions& opt) {
  const BatchLayout& L = c.layout;
  const fs::path sbatch = slurm_program("sbatch"), squeue = slurm_program("squeue"),
                 scancel = slurm_program("scancel");
  fs::create_directories(L.slurm_dir());
  const std::string self = shell_quote(sherd.string()), dir = shell_quote(c.dir.string()),
                    root = shell_quote(L.root.string());
  // One task per puzzle: the task's index is the puzzle's place in batch/puzzles.json.
  const fs::path task_script = L.slurm_dir() / "task.sh";
  write_text_atomic(task_script,
                    fmt::format("#!/bin/sh\n"
                                "# One puzzle of a sherd batch (written by sherd batch --slurm): "
                                "task I builds puzzle I of batch/puzzles.json.\n"
                                "exec {} batch {} -o {} --task \"$SLURM_ARRAY_TASK_ID\"\n",
                                self, dir, root));
  fs::permissions(task_script, fs::perms::owner_all | fs::perms::group_read |
                                   fs::perms::group_exec | fs::perms::others_read |
                                   fs::perms::others_exec);
  const std::string name = "sherd-" + c.dir.filename().string();
  std::vector<std::string> array = {sbatch.string(),
                                    "--parsable",
                                    "--job-name=" + name,
                                    "--array=" + array_spec(todo),
                                    "--output=" + (L.slurm_dir() / "%A_%a.out").string(),
                                    "--chdir=" + L.root.string()};
  array.insert(array.end(), opt.sbatch_args.begin(), opt.sbatch_args.end());
  array.push_back(task_script.string());
  const double submitted = unix_now();
  const std::string array_job = submit(array, "job array");
  std::vector<std::string> finish = {sbatch.string(),
                                     "--parsable",
                                     "--job-name=" + name + "-index",
                                     "--dependency=afterany:" + array_job,
                                     "--output=" + (L.slurm_dir() / "index_%j.out").string(),
                                     "--chdir=" + L.root.string()};
  finish.insert(finish.end(), opt.sbatch_args.begin(), opt.sbatch_args.end());
  finish.push_back("--ntasks=1");
  finish.push_back(fmt::format("--wrap=exec {} batch {} -o {} --index-only --after-array {}", self,
                               dir, root, array_job));
  std::string index_job;
  try {
    index_job = submit(finish, "index job");
  } catch (const EngineError&) {
    run_capture({scancel.string(), array_job}, 60);
    throw;
  }
  json jobs = {{"array", array_job},
               {"index", index_job},
               {"submitted", submitted},
               {"tasks", array_spec(todo)},
               {"puzzles", todo.size()},
               {"sbatch", command_line(array)},
               {"index_sbatch", command_line(finish)}};
  write_text_atomic(L.slurm_dir() / "jobs.json", jobs.dump(2) + "\n");
  std::fprintf(stderr,
               "batch: %zu puzzles submitted to Slurm as job array %s, and job %s writes %s when "
               "it ends\n",
               todo.size(), array_job.c_str(), index_job.c_str(), L.index_html().c_str());
  if (!opt.wait) {
    std::fprintf(stderr,
                 "batch: not waiting (--no-wait): follow with `squeue -j %s`; tasks "
                 "write %s/batch/slurm/%s_N.out\n",
                 array_job.c_str(), L.root.c_str(), array_job.c_str());
    return 0;
  }

  StopSignals stop;
  std::optional<Progress> progress(std::in_place, static_cast<int>(todo.size()), nullptr);
  std::set<std::size_t> reported;
  int failed = 0, squeue_errors = 0;
  const std::string ids = array_job + "," + index_job;
  auto follow = [&] {
    std::vector<std::string> running;
    for (std::size_t i : todo) {
      if (reported.count(i)) continue;
      const BatchPuzzle& p = c.puzzles[i];
      const json s = read_or_null(L.status(p.name));
      if (!s.is_object() || s.value("started", 0.0) < submitted - 1) continue;
      const std::string state = s.value("status", "");
      if (state == "running") {
        running.push_back(p.name);
        continue;
      }
      reported.insert(i);
      failed += state != "ok";
      progress->finished(fmt::format("{} {} in {:.1f} s on {}{}{}", p.name, state,
                                     s.value("seconds", 0.0), s.value("host", "?"),
                                     state == "ok" ? "" : ": ", s.value("reason", "")));
    }
    progress->tick(running);
  };
  for (;;) {
    pollfd w{stop.fd(), POLLIN, 0};
    ::poll(&w, 1, static_cast<int>(opt.poll_seconds * 1000));
    if (stop.stopped()) {
      run_capture({scancel.string(), array_job, index_job}, 60);
      for (int i = 0; i < 60 && jobs_alive(squeue, ids).value_or(false); ++i)
        ::poll(nullptr, 0, 500);
      settle_unfinished(c, array_job);
      write_index(c);
      progress.reset();
      throw Interrupted(fmt::format(
          "batch: interrupted: Slurm jobs {} and {} cancelled; finished puzzles kept, run the "
          "same command again to do the rest",
          array_job, index_job));
    }
    follow();
    const auto alive = jobs_alive(squeue, ids);
    if (!alive) {
      if (++squeue_errors >= 5)
        throw EngineError(fmt::format(
            "squeue does not answer about jobs {}: is slurmctld up? The jobs go on; `sherd batch "
            "--index-only` writes the index once they end",
            ids));
      continue;
    }
    squeue_errors = 0;
    if (!*alive) break;
  }
  follow();
  settle_unfinished(c, array_job);
  for (std::size_t i : todo)
    if (!reported.count(i)) {
      const json s = read_or_null(L.status(c.puzzles[i].name));
      const bool ran = s.is_object() && s.value("started", 0.0) >= submitted - 1;
      ++failed;
      progress->finished(
          fmt::format("{} {}", c.puzzles[i].name,
                      ran ? s.value("status", "failed") + ": " + s.value("reason", "")
                          : std::string("never started (see squeue/sacct)")));
    }
  write_index(c);
  progress.reset();  // the bar goes before the last line
  std::fprintf(stderr, "batch: Slurm job array %s ended: %zu puzzles, %d failed; %s\n",
               array_job.c_str(), todo.size(), failed, L.index_html().c_str());
  return failed == 0 ? 0 : 1;
}

}  // namespace sherd
