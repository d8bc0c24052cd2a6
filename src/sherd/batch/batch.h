#pragma once

#include <string>
#include <vector>

namespace sherd {

//! `sherd batch COLLECTION`: every puzzle of a collection, here or on Slurm.
struct BatchCommand {
  std::string collection;  //!< the folder of scans (and collection.json)
  std::string output;      //!< where index, out/ and batch/ go; "" = the collection folder
  bool force = false;      //!< run every puzzle, up to date or not
  bool dry_run = false;    //!< only say which puzzles would run, and why
  int jobs = 0;            //!< render.jobs of every build (-j); 0 = each configuration's
  bool slurm = false;      //!< submit to Slurm as a job array
  bool no_wait = false;    //!< with slurm: return once submitted
  std::vector<std::string> sbatch_args;  //!< with slurm: extra sbatch options
  bool index_only = false;               //!< only write index.html and index.json
  std::string after_array;               //!< with index_only: the job array that ended
  int task = -1;  //!< a Slurm array task: build puzzle `task` of batch/puzzles.json
};

//! Runs the command; returns the exit code: 0 every puzzle ok, 1 some failed. Throws
//! sherd::Error for a bad collection (2) and Interrupted on Ctrl-C (130).
int run_batch_command(const BatchCommand& cmd);

}  // namespace sherd
