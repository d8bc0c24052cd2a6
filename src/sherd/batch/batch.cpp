#include "sherd/batch/batch.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <optional>

#include "sherd/base/errors.h"
#include "sherd/batch/collection.h"
#include "sherd/batch/index.h"
#include "sherd/batch/run_puzzle.h"
#include "sherd/batch/slurm.h"
#include "sherd/pipeline/run_lock.h"
#include "sherd/render/progress.h"
#include "sherd/render/stop_signals.h"

namespace sherd {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

void say(const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); }

std::string clock_text(double seconds) {
  const auto s = static_cast<long>(seconds + 0.5);
  return s >= 60 ? fmt::format("{} min {} s", s / 60, s % 60) : fmt::format("{} s", s);
}

BatchLayout layout_of(const BatchCommand& cmd) {
  return BatchLayout{
      fs::absolute(cmd.output.empty() ? fs::path(cmd.collection) : fs::path(cmd.output))
          .lexically_normal()};
}

// The puzzles one after another, each `sherd build` on every core (or -j).
int run_here(const Collection& c, const std::vector<std::size_t>& todo, const BatchCommand& cmd) {
  StopSignals stop;
  std::optional<Progress> progress(std::in_place, static_cast<int>(todo.size()), nullptr);
  PuzzleRunOptions opt;
  opt.sherd = self_executable();
  opt.jobs = cmd.jobs;
  opt.stop = &stop;
  const auto t0 = std::chrono::steady_clock::now();
  int ok = 0, failed = 0;
  for (std::size_t i : todo) {
    const BatchPuzzle& p = c.puzzles[i];
    if (stop.stopped()) break;
    progress->tick({p.name});
    opt.on_line = [&](const std::string& line) {  // the build's stage, or its "[3/9]"
      const std::string stage = line.rfind('[', 0) == 0
                                    ? "render " + line.substr(0, line.find(']') + 1)
                                    : line.substr(0, line.find(':'));
      progress->tick({fmt::format("{}: {}", p.name, stage)});
    };
    const PuzzleRun run = run_puzzle(p, c.layout, opt);
    if (run.status == "interrupted") break;
    (run.status == "ok" ? ok : failed) += 1;
    progress->finished(fmt::format("{} {} in {:.1f} s{}{}", p.name, run.status, run.seconds,
                                   run.reason.empty() ? "" : ": ", run.reason));
    write_index(c);  // the table grows as the batch goes
  }
  write_index(c);
  progress.reset();  // the bar goes before the last line
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stop.stopped())
    throw Interrupted(fmt::format(
        "batch: interrupted after {} of {} puzzles ({}): finished puzzles kept, run the same "
        "command again to do the rest",
        ok + failed, todo.size(), clock_text(wall)));
  say(fmt::format("batch: {} puzzles run in {}: {} ok, {} failed ({:.1f} puzzles an hour); {}",
                  todo.size(), clock_text(wall), ok, failed,
                  wall > 0 ? double(todo.size()) * 3600 / wall : 0.0,
                  c.layout.index_html().string()));
  return failed == 0 ? 0 : 1;
}

int index_only(const BatchCommand& cmd) {
  const BatchLayout L = layout_of(cmd);
  const Collection c = fs::exists(L.puzzles_json()) ? read_batch_plan(L)
                                                    : read_collection(cmd.collection, cmd.output);
  if (!cmd.after_array.empty()) settle_unfinished(c, cmd.after_array);
  const json index = write_index(c);
  say(fmt::format("batch: index of {} puzzles ({}): {}", c.puzzles.size(),
                  index["summary"]["statuses"].dump(), L.index_html().string()));
  return 0;
}

int one_task(const BatchCommand& cmd) {
  const BatchLayout L = layout_of(cmd);
  const Collection c = read_batch_plan(L);
  if (cmd.task < 0 || static_cast<std::size_t>(cmd.task) >= c.puzzles.size())
    throw ConfigError(fmt::format("--task {}: {} lists puzzles 0 to {}", cmd.task,
                                  L.puzzles_json().string(), c.puzzles.size() - 1));
  const BatchPuzzle& p = c.puzzles[static_cast<std::size_t>(cmd.task)];
  StopSignals stop;  // scancel sends SIGTERM: the build stops cleanly, the status says so
  PuzzleRunOptions opt;
  opt.sherd = self_executable();
  opt.jobs = cmd.jobs > 0 ? cmd.jobs : slurm_task_cpus();
  opt.stop = &stop;
  opt.on_line = [](const std::string& line) { say(line); };
  say(fmt::format("batch: task {}: {} with render.jobs {}", cmd.task, p.name, opt.jobs));
  const PuzzleRun run = run_puzzle(p, L, opt);
  say(fmt::format("batch: {} {} in {:.1f} s{}{}", p.name, run.status, run.seconds,
                  run.reason.empty() ? "" : ": ", run.reason));
  if (run.status == "interrupted") throw Interrupted("batch: " + p.name + ": " + run.reason);
  return run.status == "ok" ? 0 : 1;
}

}  // namespace

int run_batch_command(const BatchCommand& cmd) {
  if (cmd.index_only) return index_only(cmd);
  if (cmd.task >= 0) return one_task(cmd);

  const Collection c = read_collection(cmd.collection, cmd.output);
  const RunLock lock(c.layout.batch_dir());  // one batch at a time per collection
  if (const std::string array = slurm_array_running(c.layout); !array.empty())
    throw InputError(
        fmt::format("{}: Slurm job array {} of an earlier `sherd batch --slurm` is still queued or "
                    "running: wait for it (squeue -j {}) or cancel it (scancel {})",
                    c.layout.batch_dir().string(), array, array, array));
  write_batch_plan(c);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < c.puzzles.size(); ++i) {
    const std::string why = cmd.force ? "--force" : needs_run(c.puzzles[i], c.layout);
    if (cmd.dry_run)
      say(fmt::format("batch: {}: {}", c.puzzles[i].name,
                      why.empty() ? "up to date" : "would run: " + why));
    if (!why.empty()) todo.push_back(i);
  }
  say(fmt::format("batch: {} puzzles in {}: {} up to date, {} to run{}", c.puzzles.size(),
                  c.dir.string(), c.puzzles.size() - todo.size(), todo.size(),
                  cmd.slurm && !todo.empty() ? " on Slurm" : ""));
  if (cmd.dry_run) return 0;
  if (todo.empty()) {
    const json index = write_index(c);
    say("batch: nothing to do; " + c.layout.index_html().string());
    return index["summary"]["statuses"].value("ok", 0) == static_cast<int>(c.puzzles.size()) ? 0
                                                                                             : 1;
  }
  if (cmd.slurm) {
    SlurmOptions opt;
    opt.sbatch_args = cmd.sbatch_args;
    opt.wait = !cmd.no_wait;
    if (cmd.jobs > 0)
      throw ConfigError(
          "--jobs with --slurm: each task renders with the CPUs Slurm gives it; ask for them "
          "with --sbatch=--cpus-per-task=N");
    write_index(c);  // the table, pending, from the start
    return submit_to_slurm(c, todo, self_executable(), opt);
  }
  return run_here(c, todo, cmd);
}

}  // namespace sherd
