#pragma once
// Executing a study's runs in parallel (docs/studies.md): each run is the pipeline on one item
// with one variant's config and one seed, in its own results folder DIR/runs/<item>/<variant>/
// seed-<n>; its row goes to runs.jsonl as soon as it is done. A failing run is a "failed" row.
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <set>

#include "inklearn/host/study_runs.hpp"
#include "study/plan.hpp"

namespace inklearn::host::study {

struct RunnerOptions {
  int jobs = 1;
  std::size_t stop_after = 0;  ///< start at most this many runs (0 = all)
  bool quiet = false;
  bool terminal = false;  ///< a progress bar redrawn in place, else one line per run
};

struct RunnerResult {
  std::size_t total = 0;    ///< runs of the whole study
  std::size_t skipped = 0;  ///< already in runs.jsonl
  std::size_t ran = 0;      ///< run now
  std::size_t failed = 0;   ///< of those, failed
  bool complete = false;    ///< every run of the study is now in runs.jsonl
  double seconds = 0;
};

/// Runs every (item, variant, seed) of `plan` not in `completed`, appending rows to `log`.
/// Plugins are created once per worker thread (metrics) or per run by the pipeline, from the
/// plan's single registry. \throws what writing runs.jsonl throws; a run's own errors never.
RunnerResult execute_runs(const Plan& plan, const std::filesystem::path& out_dir, const std::set<RunKey>& completed,
                          RunLog& log, const RunnerOptions& options, std::ostream& progress);

/// The results folder of one run, relative to the study's folder.
std::filesystem::path run_folder(const Item& item, const Variant& variant, std::uint64_t seed);

}  // namespace inklearn::host::study
