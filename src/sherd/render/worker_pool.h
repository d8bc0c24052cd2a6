#pragma once

#include <mutex>
#include <string>
#include <vector>

#include "sherd/render/engine.h"
#include "sherd/render/process.h"

namespace sherd {

//! Engine workers (see Engine::worker_argv) started ahead of render_jobs, so
//! that their start-up (Node, compiling the WebAssembly) overlaps other work,
//! and kept between render_jobs calls. Thread-safe: one thread may start it
//! while another renders.
class WorkerPool {
 public:
  //! Keeps at most `size` workers; 0 = one per core.
  explicit WorkerPool(int size = 0);
  ~WorkerPool();  //!< kills the idle workers
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  //! Starts workers of engine until the pool is full; does nothing for an
  //! engine without a worker mode. Throws EngineError if one cannot start.
  void start(const Engine& engine);
  //! The same for a worker command line (e.g. likely_worker_argv()).
  void start(const std::vector<std::string>& worker_argv);
  //! An idle worker of engine (started by start() or given back), or a
  //! Child with pid -1 if there is none.
  Child take(const Engine& engine);
  //! Keeps a live idle worker of engine for the next job, or kills it when
  //! the pool is full or holds another engine's workers.
  void give_back(const Engine& engine, Child child);
  //! Kills the idle workers.
  void stop();
  //! How many idle workers the pool holds.
  std::size_t idle() const;

 private:
  int size_;
  mutable std::mutex mutex_;
  std::vector<std::string> argv_;  // the engine whose workers idle_ holds
  std::vector<Child> idle_;
};

}  // namespace sherd
