#include "sherd/base/cancel.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "sherd/base/errors.h"

namespace sherd::cancel {
namespace {

using Clock = std::chrono::steady_clock;

// How long a stage has to reach a check after a signal, and to unwind once it has.
constexpr auto kGrace = std::chrono::milliseconds(300);
constexpr auto kUnwindGrace = std::chrono::milliseconds(1000);

std::atomic<bool> g_installed{false}, g_acknowledged{false};
std::atomic<int> g_signals{0};
int g_poll[2] = {-1, -1};  // written once per signal, never drained: readable once cancelled
int g_wake[2] = {-1, -1};  // the backstop's

void on_signal(int) {
  g_signals.fetch_add(1);
  const char c = 1;
  [[maybe_unused]] auto a = ::write(g_poll[1], &c, 1);
  [[maybe_unused]] auto b = ::write(g_wake[1], &c, 1);
}

struct Registry {
  std::mutex mutex;
  std::map<int, std::pair<Step, std::function<void()>>> steps;
  int next = 0;
};

Registry& registry() {
  static Registry r;
  return r;
}

// Every child of every thread of this process, with its process group (the
// engines run in groups of their own, with what they start).
void kill_children() {
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::ifstream in(task.path() / "children");
    for (long pid = 0; in >> pid;)
      if (pid > 0) {
        ::kill(static_cast<pid_t>(-pid), SIGKILL);
        ::kill(static_cast<pid_t>(pid), SIGKILL);
      }
  }
}

[[noreturn]] void backstop() {
  char c = 0;
  while (::read(g_wake[0], &c, 1) < 0 && errno == EINTR) {
  }
  const auto t0 = Clock::now();
  // A second signal stops at once.
  while (g_signals.load() < 2 && Clock::now() - t0 < (g_acknowledged ? kUnwindGrace : kGrace))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  file_mutex().lock();  // never unlocked: nothing is created or renamed after the cleanup
  kill_children();
  // Held until the end too: a cleanup's owner cannot go away while it runs.
  registry().mutex.lock();
  std::vector<std::pair<Step, std::function<void()>>> steps;
  for (const auto& [id, s] : registry().steps) steps.push_back(s);
  std::stable_sort(steps.begin(), steps.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [step, fn] : steps) {
    try {
      fn();
    } catch (...) {
    }
  }
  std::fprintf(stderr,
               "sherd: interrupted: stopped; the output folder is as the last good build left it "
               "(or without this run's files): run the same command again to build anew\n");
  std::fflush(stderr);
  ::_exit(130);
}

}  // namespace

void install() {
  if (g_installed.exchange(true)) return;
  if (::pipe2(g_poll, O_CLOEXEC | O_NONBLOCK) != 0 || ::pipe2(g_wake, O_CLOEXEC) != 0)
    throw EngineError("cannot create a pipe for signal handling");
  ::fcntl(g_wake[1], F_SETFL, O_NONBLOCK);
  std::thread(backstop).detach();
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  struct sigaction old {};
  ::sigaction(SIGINT, nullptr, &old);
  if (old.sa_handler != SIG_IGN) ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;  // a worker that died must not kill us when we write its stdin
  ::sigaction(SIGPIPE, &ignore, nullptr);
}

bool installed() { return g_installed.load(); }

bool requested() { return g_signals.load() > 0; }

void request() {
  if (g_installed)
    on_signal(0);
  else
    g_signals.fetch_add(1);
}

void throw_if_cancelled(std::string_view where) {
  if (!requested()) return;
  acknowledge();
  throw Interrupted((where.empty() ? std::string() : std::string(where) + ": ") +
                    "interrupted; run the same command again to do the rest");
}

int fd() { return g_poll[0]; }

void acknowledge() { g_acknowledged = true; }

std::mutex& file_mutex() {
  static std::mutex m;
  return m;
}

int on_backstop(Step step, std::function<void()> fn) {
  std::lock_guard lock(registry().mutex);
  const int id = registry().next++;
  registry().steps.emplace(id, std::make_pair(step, std::move(fn)));
  return id;
}

void remove_backstop(int id) {
  std::lock_guard lock(registry().mutex);
  registry().steps.erase(id);
}

}  // namespace sherd::cancel
