#pragma once
/// \file study.hpp
/// `inklearn bench STUDY.json --out DIR`: comparison studies (docs/studies.md). A study is a base
/// pipeline config, items, named variants (merge patches on the base), metrics and seeds; every
/// item x variant x seed is one run of the pipeline, recorded in DIR/runs.jsonl as soon as it is
/// done, and summarised in DIR/summary.md and DIR/summary.csv with figures.
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

namespace inklearn::host::study {

/// The only study schema_version this host reads.
inline constexpr int kStudySchemaVersion = 1;

/// RFC 7386 JSON merge patch: an object patch merges into an object target key by key (a null
/// value removes the key), recursively; any other patch replaces the target.
nlohmann::json merge_patch(nlohmann::json target, const nlohmann::json& patch);

struct StudyOptions {
  std::filesystem::path study_file;
  std::filesystem::path out;                  ///< results folder
  std::optional<std::filesystem::path> data;  ///< --data: another folder of items
  int jobs = 1;                               ///< runs in parallel
  bool resume = false;                        ///< continue a study already in `out`
  bool quiet = false;                         ///< no progress output
  bool terminal = false;                      ///< progress as a bar redrawn in place (stderr is a terminal)
  std::size_t stop_after = 0;                 ///< stop after this many new runs, before the summary (0 = all)
  std::vector<std::filesystem::path> plugin_dirs;
};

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
