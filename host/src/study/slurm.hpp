#pragma once
// `inklearn bench STUDY --out DIR --slurm` (docs/studies.md, "On a Slurm cluster"): the runs
// still missing from DIR are packed into array tasks (groups that share fits stay in one task),
// written as a manifest DIR/slurm/submission-<k>.json, and submitted as one or more job arrays
// plus a summary job that runs after them (afterany). Each task is `inklearn bench ... --resume
// --slurm-task MANIFEST:INDEX`: the ordinary worker processes on the task's CPUs, appending to
// DIR/runs.jsonl. What is missing after a kill is found from DIR's own files, never from sacct.
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <set>
#include <string>

#include "inklearn/host/study.hpp"
#include "inklearn/host/study_runs.hpp"
#include "study/plan.hpp"

namespace inklearn::host::study {

/// What the cluster allows and holds (scontrol show config, sinfo).
struct SlurmCluster {
  std::size_t max_array_size = 1001, max_job_count = 10000;
  std::size_t cpus = 1;  ///< in `partition`, or in the whole cluster
};

/// Checks that Slurm's programs are on PATH and its controller answers, and reads its limits.
/// Waits only on the Slurm commands, so the study is planned meanwhile (command.cpp).
/// \throws ConfigError naming what is missing.
SlurmCluster read_slurm_cluster(const std::string& partition);

/// Submits the runs of `plan` not in `done` (and not running now) and, unless --no-wait, waits
/// for the summary job showing progress. \throws ConfigError when Slurm refuses the jobs,
/// DataError when runs are still missing at the end.
void submit_to_slurm(const StudyOptions& options, const SlurmCluster& cluster, const Plan& plan,
                     const std::filesystem::path& dir, const std::set<RunKey>& done, std::ostream& out,
                     std::ostream& err);

/// The runs of one task of a submission: `spec` is MANIFEST:INDEX.
/// \throws ConfigError when the manifest cannot be read or has no such task.
std::set<RunKey> slurm_task_runs(const std::string& spec);

/// The file a task of submission `spec` (MANIFEST:INDEX) creates once it has written the study's
/// summary, having recorded its last run: MANIFEST.summarised. The waiting `--slurm` returns when
/// it appears (and the arrays have left the queue), and the summary job then has nothing to do.
std::filesystem::path summary_marker(const std::string& spec);

}  // namespace inklearn::host::study
