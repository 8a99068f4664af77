#pragma once
/// \file study_runs.hpp
/// `runs.jsonl` of a comparison study (docs/studies.md): one JSON object per line, one line per
/// finished run (item x variant x seed), appended as soon as the run is done, so that a killed
/// study can be resumed where it stopped.
#include <cstdint>
#include <filesystem>
#include <functional>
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

/// Appends rows to runs.jsonl. Each row is one write() of a complete line to a file opened with
/// O_APPEND, under an exclusive flock(), so several processes (Slurm tasks of one study) can
/// append to the same file; before writing, a torn last line (a writer killed in mid-line, which
/// cannot hold the lock any more) is cut off. The file is fdatasync()ed at most once a second
/// and when the log is closed: a killed process loses nothing it wrote, a lost machine at most
/// the last second. Safe to call from several threads.
class RunLog {
 public:
  /// Opens (creates) `file` for appending and cuts off a torn last line.
  /// \throws DataError when the file cannot be opened or written.
  explicit RunLog(std::filesystem::path file);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;
  /// \throws DataError when the line cannot be written (disk full).
  void append(const nlohmann::json& row);
  /// Rewrites the file (a new file renamed over it, under the lock) without the rows for which
  /// `drop` is true; returns how many were dropped (`--retry-failed`). Only while no other
  /// process appends to the file (a resume, before its runs start).
  std::size_t remove_rows(const std::function<bool(const nlohmann::json&)>& drop);
  /// True when opening cut off a torn last line.
  bool dropped_torn_tail() const { return dropped_tail_; }

 private:
  void cut_torn_tail();  // with the lock held
  std::filesystem::path file_;
  std::mutex mutex_;
  int fd_ = -1;
  bool dropped_tail_ = false;
  std::int64_t last_sync_ns_ = 0;
};

}  // namespace inklearn::host::study
