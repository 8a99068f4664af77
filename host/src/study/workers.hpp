#pragma once
// Worker processes of a study (docs/studies.md, "Worker processes"): the groups of runs (runs
// sharing fits) are run by `jobs` child processes forked from the study's process, each taking
// one group after another, so a plugin that segfaults, aborts, exhausts its memory limit or never
// returns costs only the run it was in (and a new child is forked for what is left). A child
// sends each finished run's row over a socket; the parent alone writes runs.jsonl.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/host/fit_cache.hpp"

namespace inklearn::host::study {

/// One run of the plan: indices into plan.items, plan.variants and plan.seeds.
struct Task {
  std::size_t item, variant, seed;
};

struct WorkerLimits {
  int jobs = 1;                     ///< worker processes at a time
  double run_seconds = 600;         ///< a run taking longer is killed and recorded as failed (0 = no limit)
  std::uint64_t run_memory_mb = 0;  ///< address space a worker may add for its runs (RLIMIT_AS; 0 = no limit)
};

/// What the pool calls: `run` in the child (one run, with the group's fit cache), `failed` in
/// the parent (the row of a run its worker died in, with the reason and the seconds it took),
/// `done` in the parent for
/// every row in the order they arrive.
struct WorkerCalls {
  std::function<nlohmann::json(const Task&, FitCache&)> run;
  std::function<nlohmann::json(const Task&, const std::string& error, double seconds)> failed;
  std::function<void(const nlohmann::json&)> done;
};

/// Runs `groups` (each one after another in one worker, on a fit cache of its own) on at most
/// `limits.jobs` worker processes, each forked once and given group after group. A worker that
/// dies takes only its current run with it: that run gets a failed row naming the signal, the
/// time limit or the exit status, and the rest of its group goes on in a new worker. A worker
/// whose address space has grown by more than half the memory limit is replaced after its group. \throws what `done`
/// throws (runs.jsonl cannot be written), after stopping the workers; DataError when no process can be started.
void run_in_workers(const std::vector<std::vector<Task>>& groups, const WorkerLimits& limits, const WorkerCalls& calls);

}  // namespace inklearn::host::study
