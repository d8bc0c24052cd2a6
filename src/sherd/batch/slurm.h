#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "sherd/batch/collection.h"

namespace sherd {

//! How `sherd batch --slurm` submits a collection.
struct SlurmOptions {
  std::vector<std::string> sbatch_args;  //!< given to both sbatch calls as they are
  bool wait = true;                      //!< false: return once submitted (--no-wait)
  double poll_seconds = 2;               //!< how often squeue is asked while waiting
};

//! Submits the puzzles `todo` (indices into c.puzzles) as one Slurm job array (one task per
//! puzzle: `sherd batch --task I`) and a job that depends on it (afterany) and writes the
//! index (`sherd batch --index-only`); records both in ROOT/batch/slurm/jobs.json. With
//! wait, follows them with squeue (one progress line), writes the index and returns the
//! exit code (0: every puzzle ok, 1: some failed); Ctrl-C cancels both jobs (scancel) and
//! throws Interrupted. Throws EngineError when sbatch is missing or refuses.
int submit_to_slurm(const Collection& c, const std::vector<std::size_t>& todo,
                    const std::filesystem::path& sherd, const SlurmOptions& opt);

//! The job array of an earlier `sherd batch --slurm` into this layout that squeue still
//! lists (pending or running), or "" when there is none (or no Slurm here).
std::string slurm_array_running(const BatchLayout& layout);

//! The CPUs Slurm gave this task: SLURM_CPUS_PER_TASK, else SLURM_JOB_CPUS_PER_NODE, else
//! the CPUs this process may run on; 0 when none of them says.
int slurm_task_cpus();

//! Puzzles whose status still says "running" in Slurm job array `array_job` although the
//! array has ended (cancelled, time limit, node failure) are recorded as failed, naming
//! the task's output file.
void settle_unfinished(const Collection& c, const std::string& array_job);

}  // namespace sherd
