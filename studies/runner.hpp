#pragma once
// The one ensemble runner behind every study: a list of independent tasks,
// run on threads (and on MPI ranks when started under mpirun), each result
// stored as it finishes so that a rerun skips what is done.
//
// Determinism: a task's result depends only on the task (its scene and the
// seed derived from the study's seed and the task's id), never on which
// thread or rank ran it or when; results come back in task order. So a study
// gives the same bits for any --jobs and any number of ranks.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "studies/record.hpp"

namespace granflow::studies {

struct Task {
  std::string id;     // unique within the study, file-name safe: the task file is DIR/tasks/<id>.txt
  std::string input;  // everything the result depends on (scene text, settings): its hash guards reuse
  // An estimate of its work (disk-steps; 0: unknown). The runner starts the
  // costliest first: a long task drawn last would leave the other workers
  // idle at the end (the paper-size scaling study, its largest runs last,
  // kept one of two cores idle for its last 8 minutes). Never part of the result.
  double cost = 0.0;
};

struct RunnerOptions {
  std::string label = "study";  // progress lines start with it
  // Worker threads per process; 0: every core (std::thread::hardware_concurrency)
  // without MPI, 1 per rank under mpirun.
  int jobs = 0;
  std::string dir;  // where task files go (DIR/tasks/); empty: nothing stored, nothing resumed
  bool quiet = false;
};

struct EnsembleOutcome {
  bool root = true;              // false on MPI ranks other than 0: they hold no results
  std::vector<Record> results;   // one per task, in task order (root only)
  std::size_t computed = 0;      // run now
  std::size_t reused = 0;        // read back from DIR
  double wall_seconds = 0.0;
  // CPU seconds of the tasks run now, summed over threads and ranks; each
  // task's own is in DIR/tasks/<id>.cost (never in its result, whose bits
  // must not depend on the machine).
  double cpu_seconds = 0.0;
  int ranks = 1;
  int jobs = 1;
  std::vector<std::size_t> tasks_per_rank;  // of those run now, how many each rank ran
};

// Runs work(i) for every task i whose result is not already in options.dir,
// costliest first (ties in task order).
// work must be a pure function of tasks[i] (it runs on any thread of any rank).
// A task file whose input hash differs from the task's is refused (InputError:
// DIR holds another study's results). An exception from work stops the study
// and is rethrown here (under MPI it aborts every rank).
EnsembleOutcome run_ensemble(const std::vector<Task>& tasks, const std::function<Record(std::size_t)>& work,
                             const RunnerOptions& options);

// The seed of a task: derive_seed(study seed, FNV-1a of its id), its top 63 bits.
std::uint64_t task_seed(std::uint64_t study_seed, const std::string& task_id);

// Writes `text` to `path` atomically: a temporary file in the same folder,
// flushed, then renamed over `path`.
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace granflow::studies
