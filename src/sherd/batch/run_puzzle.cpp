#include "sherd/batch/run_puzzle.h"

#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>

#include "sherd/base/errors.h"
#include "sherd/render/process.h"
#include "sherd/render/stop_signals.h"
#include "sherd/scad/emit.h"

namespace sherd {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

std::string env_or(const char* name, const std::string& fallback = "") {
  const char* v = std::getenv(name);
  return v ? v : fallback;
}

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string one_line(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  constexpr std::size_t kLongest = 300;
  if (s.size() > kLongest) {
    std::size_t cut = kLongest - 4;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
    s = s.substr(0, cut) + " ...";
  }
  return s;
}

void write_status(const BatchLayout& layout, const std::string& name, const json& status) {
  write_text_atomic(layout.status(name), status.dump(2) + "\n");
}

}  // namespace

fs::path self_executable() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("cannot find this executable (/proc/self/exe): run sherd by its path");
  return p;
}

std::string failure_reason(int exit_code, const std::string& log, const fs::path& manifest) {
  std::vector<std::string> lines;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  // sherd's own error line ("sherd: error: ..."), the last one it printed.
  for (auto it = lines.rbegin(); it != lines.rend(); ++it)
    if (it->rfind("sherd: ", 0) == 0) {
      std::string s = it->substr(7);
      if (s.rfind("error: ", 0) == 0) s = s.substr(7);
      return s;  // already one line, cut by sherd itself where it names the whole message
    }
  if (exit_code == 1) {
    // Verify failed: the first piece (or core section) that failed, from the manifest.
    std::ifstream m(manifest);
    json j = json::parse(m, nullptr, false);
    if (j.is_object()) {
      for (const char* part : {"pieces", "core"})
        for (const json& p : j.value(part, json::array()))
          if (!p.value("ok", true) && p.contains("problems") && !p["problems"].empty())
            return one_line(fmt::format("verify: {}: {}", p.value("name", "?"),
                                        p["problems"][0].is_string()
                                            ? p["problems"][0].get<std::string>()
                                            : p["problems"][0].dump()));
      for (const json& problem : j.value("problems", json::array()))
        return one_line("verify: " + (problem.is_string() ? problem.get<std::string>() : ""));
    }
    for (auto it = lines.rbegin(); it != lines.rend(); ++it)
      if (it->find("failed") != std::string::npos || it->find("FAIL") != std::string::npos)
        return one_line(*it);
    return "render or verify failed";
  }
  if (!lines.empty() && exit_code != 0) return one_line(lines.back());
  return fmt::format("exit code {}", exit_code);
}

PuzzleRun run_puzzle(const BatchPuzzle& p, const BatchLayout& layout, const PuzzleRunOptions& opt) {
  const fs::path log_path = layout.log(p.name);
  fs::create_directories(log_path.parent_path());
  fs::create_directories(layout.status(p.name).parent_path());
  std::vector<std::string> argv = {opt.sherd.string(), "build", layout.config(p.name).string()};
  if (opt.jobs > 0) {
    argv.push_back("-j");
    argv.push_back(std::to_string(opt.jobs));
  }
  json status = {{"name", p.name},
                 {"scan", p.scan},
                 {"variant", p.variant},
                 {"status", "running"},
                 {"checksum", p.checksum},
                 {"host", host_name()},
                 {"jobs", opt.jobs},
                 {"started", unix_now()},
                 {"command", command_line(argv)},
                 {"log", fs::relative(log_path, layout.root).string()}};
  if (const std::string job = env_or("SLURM_ARRAY_JOB_ID", env_or("SLURM_JOB_ID")); !job.empty())
    status["slurm"] = {{"job", job}, {"task", env_or("SLURM_ARRAY_TASK_ID")}};
  write_status(layout, p.name, status);

  std::ofstream log(log_path, std::ios::trunc);
  log << "$ " << command_line(argv) << "\n";
  log.flush();
  PuzzleRun run;
  const auto t0 = Clock::now();
  std::string all, pending;
  int wait_status = 0;
  bool stopping = false;
  try {
    Child child = spawn_child(argv);
    bool open = true;
    Clock::time_point stop_sent{};
    while (open) {
      pollfd fds[2] = {{child.out_fd, POLLIN, 0}, {opt.stop ? opt.stop->fd() : -1, POLLIN, 0}};
      ::poll(fds, opt.stop ? 2 : 1, 1000);
      std::string got;
      open = read_available(child.out_fd, got);
      if (!got.empty()) {
        log << got;
        log.flush();
        all += got;
        pending += got;
        for (std::size_t nl; (nl = pending.find('\n')) != std::string::npos;) {
          if (opt.on_line) opt.on_line(pending.substr(0, nl));
          pending.erase(0, nl + 1);
        }
      }
      if (opt.stop && opt.stop->stopped() && !stopping) {
        stopping = true;  // the build cleans up and exits 130 within a second
        stop_sent = Clock::now();
        ::kill(-child.pid, SIGINT);
      }
      if (stopping && Clock::now() - stop_sent > std::chrono::seconds(20)) {
        kill_child(child);
        open = false;
        wait_status = -1;
      }
    }
    if (child.pid > 0) {
      while (::waitpid(child.pid, &wait_status, 0) < 0 && errno == EINTR) {
      }
      ::kill(-child.pid, SIGKILL);  // what the build may have left in its group
      close_pipes(child);
    }
  } catch (const EngineError& e) {
    all += std::string("sherd: error: ") + e.what() + "\n";
    wait_status = -1;
    log << all;
  }
  run.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const fs::path manifest = layout.puzzle_dir(p.name) / "manifest.json";
  if (wait_status >= 0 && WIFEXITED(wait_status)) {
    run.exit_code = WEXITSTATUS(wait_status);
    if (run.exit_code == 0) {
      run.status = "ok";
    } else if (run.exit_code == 130 || stopping) {
      run.status = "interrupted";
      run.reason = "interrupted; run the batch again to do the rest";
    } else {
      run.status = "failed";
      run.reason = failure_reason(run.exit_code, all, manifest);
    }
  } else {
    run.exit_code = -1;
    run.status = stopping ? "interrupted" : "failed";
    run.reason = stopping ? "interrupted; run the batch again to do the rest"
                 : wait_status >= 0
                     ? fmt::format("sherd build was {}", describe_wait_status(wait_status))
                     : failure_reason(2, all, manifest);
  }
  log << fmt::format("batch: {} in {:.1f} s{}{}\n", run.status, run.seconds,
                     run.reason.empty() ? "" : ": ", run.reason);
  status["status"] = run.status;
  status["exit_code"] = run.exit_code;
  status["reason"] = run.reason;
  status["seconds"] = run.seconds;
  status["finished"] = unix_now();
  write_status(layout, p.name, status);
  return run;
}

}  // namespace sherd
