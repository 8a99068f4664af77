#pragma once
/// \file study_runs.hpp
/// `runs.jsonl` of a comparison study (docs/studies.md): one JSON object per line, one line per
/// finished run (item x variant x seed), appended as soon as the run is done, so that a killed
/// study can be resumed where it stopped.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

namespace inklearn::host::study {

/// Identifies one run of a study.
struct RunKey {
  std::string item;     ///< item key (file-safe, e.g. "6c34" or "CShape")
  std::string variant;  ///< variant name
  std::uint64_t seed = 0;
  bool operator<(const RunKey& o) const { return std::tie(item, variant, seed) < std::tie(o.item, o.variant, o.seed); }
  bool operator==(const RunKey& o) const { return item == o.item && variant == o.variant && seed == o.seed; }
};

/// The key of a runs.jsonl row (its "item", "variant" and "seed").
RunKey run_key(const nlohmann::json& row);

/// What a runs.jsonl holds.
struct RunLogContents {
  std::vector<nlohmann::json>
      rows;  ///< complete rows, in file order; a later row for the same key replaces nothing (the first wins)
  std::uintmax_t valid_bytes = 0;  ///< length of the file up to the end of the last complete line
  bool partial_tail = false;       ///< the file ended in a line that was cut off (a killed study)
};

/// Reads `file` (absent = empty). A last line without its newline, or that is not valid JSON, is
/// a run cut off by a kill: it is left out and reported as `partial_tail`.
/// \throws DataError naming the file and line when an earlier line is not a JSON object with
/// item, variant and seed.
RunLogContents read_run_log(const std::filesystem::path& file);

/// The set of keys already in `contents` (the runs a resumed study skips).
std::set<RunKey> completed_runs(const RunLogContents& contents);

/// Appends rows to runs.jsonl, one line each, flushed at once; safe to call from several threads.
class RunLog {
 public:
  /// Opens `file` for appending after cutting it to `keep_bytes` (drops a partial last line).
  /// \throws DataError when the file cannot be written.
  RunLog(std::filesystem::path file, std::uintmax_t keep_bytes);
  /// \throws DataError when the line cannot be written (disk full).
  void append(const nlohmann::json& row);

 private:
  std::filesystem::path file_;
  std::mutex mutex_;
  std::ofstream out_;
};

}  // namespace inklearn::host::study
