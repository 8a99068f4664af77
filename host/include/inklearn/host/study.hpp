#pragma once
/// \file study.hpp
/// `inklearn bench STUDY.json --out DIR`: comparison studies (docs/studies.md). A study is a base
/// pipeline config, items, named variants (merge patches on the base), metrics and seeds; every
/// item x variant x seed is one run of the pipeline, recorded in DIR/runs.jsonl as soon as it is
/// done, and summarised in DIR/summary.md and DIR/summary.csv with figures.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace CLI {
class App;
}

namespace inklearn::host::study {

/// The only study schema_version this host reads.
inline constexpr int kStudySchemaVersion = 1;

/// The smallest per-run memory limit (limits.run_memory_mb, --run-memory) other than 0 (no
/// limit): below it a worker cannot even map the image codecs (OpenCV's with their libraries:
/// about 130 MiB of address space, measured), so every run would fail (docs/studies.md, "Worker
/// processes and per-run limits").
inline constexpr std::uint64_t kMinRunMemoryMb = 256;

/// RFC 7386 JSON merge patch: an object patch merges into an object target key by key (a null
/// value removes the key), recursively; any other patch replaces the target.
nlohmann::json merge_patch(nlohmann::json target, const nlohmann::json& patch);

struct StudyOptions {
  std::filesystem::path study_file;
  std::filesystem::path out;                   ///< results folder
  std::optional<std::filesystem::path> data;   ///< --data: another folder of items
  int jobs = 1;                                ///< runs in parallel
  bool resume = false;                         ///< continue a study already in `out`
  bool quiet = false;                          ///< no progress output
  bool terminal = false;                       ///< progress as a bar redrawn in place (stderr is a terminal)
  std::size_t stop_after = 0;                  ///< stop after this many new runs, before the summary (0 = all)
  bool retry_failed = false;                   ///< with resume: run the failed runs again
  std::optional<double> run_seconds;           ///< --run-timeout: overrides the study's limits.run_seconds
  std::optional<std::uint64_t> run_memory_mb;  ///< --run-memory: overrides limits.run_memory_mb
  std::string shard;                           ///< --shard I/N: run only the I-th of N slices (no summary)
  bool summary_only = false;                   ///< write the summary of what DIR holds; run nothing
  std::string action = "run";                  ///< "run", "merge" (`bench merge`) or "status" (`bench status`)
  std::vector<std::filesystem::path> dirs;     ///< the folders of `bench merge` / `bench status`
  bool force = false;                          ///< `bench merge --force`: replace an existing --out
  // --slurm: submit the study to Slurm as job arrays (docs/studies.md, "On a Slurm cluster").
  bool slurm = false;
  std::size_t runs_per_task = 0;                 ///< runs packed into one array task (0 = from the cluster's size)
  std::size_t max_array = 0;                     ///< array tasks per job array (0 = the cluster's MaxArraySize)
  std::string partition;                         ///< --partition
  std::string time_limit;                        ///< --time (per task)
  int cpus_per_task = 0;                         ///< --cpus-per-task (0 = --jobs)
  bool no_wait = false;                          ///< submit and return
  std::vector<std::string> slurm_options_given;  ///< the --slurm-only options given (refused without --slurm)
  std::string slurm_task;                        ///< FILE:INDEX: run one task of a submission (the array's script)
  std::vector<std::filesystem::path> plugin_dirs;
};

/// A `--shard I/N` spec: slice `index` (0-based) of `count`.
struct Shard {
  std::size_t index = 0, count = 1;
};

/// Parses "I/N" (1 <= I <= N). \throws ConfigError naming the spec and what is wrong.
Shard parse_shard(const std::string& spec);

/// `inklearn bench merge DIR... --out OUT`: the runs of several folders of one study (shards)
/// in one folder with its summary, as if it had run there. \throws ConfigError when the folders
/// hold different studies, a run twice with different results, OUT exists (without `force`: with
/// it OUT is replaced) or OUT is or holds one of `dirs`; nothing is written then.
void merge_studies(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out_dir,
                   const std::vector<std::filesystem::path>& plugin_dirs, std::ostream& out, bool force = false);

/// Refuses a folder that is not a study folder: \throws ConfigError when `dir` is missing, a
/// file, or has no study.resolved.json (what `bench status`, `bench merge`, `report` and
/// `bench --resume` on a non-empty folder check). \return the study.resolved.json document.
nlohmann::json read_study_folder_resolved(const std::filesystem::path& dir);

/// `inklearn bench status DIR`: how many runs are done, failed, pending and running.
void study_status(const std::filesystem::path& dir, std::ostream& out);

/// The options of `inklearn bench` beyond the basic ones (limits, --retry-failed, --shard, ...),
/// added to its CLI11 command.
void add_bench_options(CLI::App& bench, StudyOptions& options);

/// `inklearn bench ...`: run_study, merge_studies or study_status as options.action says.
void run_bench(const StudyOptions& options, std::ostream& out, std::ostream& err);

/// True when `file` is a JSON object with "variants" and "base": a study, not a run config.
bool is_study_file(const std::filesystem::path& file);

/// `inklearn validate STUDY.json`: every check of run_study before its first run (schema,
/// variants, items, metrics, each run's config and plugins); prints a one-line summary.
/// \throws ConfigError naming the JSON pointer of what is wrong.
void validate_study(const std::filesystem::path& file, const std::vector<std::filesystem::path>& plugin_dirs,
                    std::ostream& out);

/// Loads and checks the study (schema with JSON pointers, variants, items, metrics, every run's
/// config and plugins) before any run starts, then runs what is not yet in runs.jsonl and
/// writes the summary and figures. A failing run is recorded as failed, never fatal.
/// \throws ConfigError (bad study, an existing `out` without --resume, a changed study on
/// --resume), DataError (unreadable files).
void run_study(const StudyOptions& options, std::ostream& out, std::ostream& err);

}  // namespace inklearn::host::study
