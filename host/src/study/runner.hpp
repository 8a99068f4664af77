#pragma once
// Executing a study's runs in parallel (docs/studies.md): each run is the pipeline on one item
// with one variant's config and one seed, in its own results folder DIR/runs/<item>/<variant>/
// seed-<n>; its row goes to runs.jsonl as soon as it is done. A failing run is a "failed" row.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <set>

#include "inklearn/host/study.hpp"
#include "inklearn/host/study_runs.hpp"
#include "study/plan.hpp"
#include "study/workers.hpp"

namespace inklearn::host::study {

struct RunnerOptions {
  int jobs = 1;
  std::size_t stop_after = 0;  ///< start at most this many runs (0 = all)
  bool quiet = false;
  bool terminal = false;                 ///< a progress bar redrawn in place, else one line per run
  double run_seconds = 600;              ///< per-run time limit (0 = none)
  std::uint64_t run_memory_mb = 0;       ///< per-run memory limit over what a worker starts with (0 = none)
  Shard shard;                           ///< run only this slice of the study's groups
  std::optional<std::set<RunKey>> only;  ///< run only these runs (a Slurm task's share)
};

struct RunnerResult {
  std::size_t total = 0;    ///< runs of the study (of its shard)
  std::size_t skipped = 0;  ///< already in runs.jsonl
  std::size_t ran = 0;      ///< run now
  std::size_t failed = 0;   ///< of those, failed
  bool complete = false;    ///< every run of the study is now in runs.jsonl
  double seconds = 0;
};

/// Runs every (item, variant, seed) of `plan` not in `completed`, appending rows to `log`, in
/// `jobs` worker processes (workers.hpp): a run that crashes its worker, exceeds the time or
/// memory limit or throws is a failed row. Metric plugins are created once, before the workers
/// are forked; the pipeline creates its own instances per run. \throws what writing
/// runs.jsonl throws; a run's own errors never.
RunnerResult execute_runs(const Plan& plan, const std::filesystem::path& out_dir, const std::set<RunKey>& completed,
                          RunLog& log, const RunnerOptions& options, std::ostream& progress);

/// Every run of the study in groups, in plan order (item, then variant, then seed): the runs of
/// one item and seed whose configs give a fit-sharing key form one group, run one after another
/// by one worker on one FitCache (the runs with the same key share fits; all of them share the
/// analyses that the pipeline and the metric plugins keep of the item's reference image); a run
/// without a key is a group of one.
std::vector<std::vector<Task>> study_groups(const Plan& plan);

/// The groups of slice `shard`: a contiguous stretch, about 1/count of them; slices of every
/// count partition the groups, so a group is never split.
std::vector<std::vector<Task>> shard_groups(std::vector<std::vector<Task>> groups, const Shard& shard);

/// The name of a run's marker in DIR/.running/, flock()ed while the run is in progress.
std::string running_mark_name(const std::string& item, const std::string& variant, std::uint64_t seed);

/// True when the run's marker in `out_dir`/.running is locked by a live process.
bool run_in_progress(const std::filesystem::path& out_dir, const RunKey& key);

/// The results folder of one run, relative to the study's folder.
std::filesystem::path run_folder(const Item& item, const Variant& variant, std::uint64_t seed);

}  // namespace inklearn::host::study
