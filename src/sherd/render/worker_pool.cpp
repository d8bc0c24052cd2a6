#include "sherd/render/worker_pool.h"

#include <signal.h>

#include <algorithm>
#include <thread>

namespace sherd {

WorkerPool::WorkerPool(int size)
    : size_(size > 0 ? size : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))) {
}

WorkerPool::~WorkerPool() { stop(); }

void WorkerPool::start(const Engine& engine) { start(engine.worker_argv); }

void WorkerPool::start(const std::vector<std::string>& worker_argv) {
  if (worker_argv.empty()) return;
  std::lock_guard lock(mutex_);
  if (argv_ != worker_argv) {
    for (Child& c : idle_) kill_child(c);
    idle_.clear();
    argv_ = worker_argv;
  }
  while (static_cast<int>(idle_.size()) < size_)
    idle_.push_back(spawn_child(worker_argv, {.pipe_stdin = true, .separate_stderr = true}));
}

Child WorkerPool::take(const Engine& engine) {
  std::lock_guard lock(mutex_);
  if (idle_.empty() || argv_ != engine.worker_argv) return Child{};
  Child c = idle_.back();
  idle_.pop_back();
  return c;
}

void WorkerPool::give_back(const Engine& engine, Child child) {
  if (child.pid < 0) return;
  std::lock_guard lock(mutex_);
  if (argv_.empty()) argv_ = engine.worker_argv;
  if (argv_ == engine.worker_argv && static_cast<int>(idle_.size()) < size_)
    idle_.push_back(child);
  else
    kill_child(child);
}

void WorkerPool::stop() {
  std::lock_guard lock(mutex_);
  // All signalled first, then reaped: each takes ~10 ms to be torn down.
  for (Child& c : idle_)
    if (c.pid > 0) ::kill(-c.pid, SIGKILL);
  for (Child& c : idle_) kill_child(c);
  idle_.clear();
}

std::size_t WorkerPool::idle() const {
  std::lock_guard lock(mutex_);
  return idle_.size();
}

}  // namespace sherd
