#pragma once
/// \file report.hpp
/// `inklearn report DIR [--out FILE.html]`: one self-contained HTML page for a study folder
/// (docs/report.md) -- the summary tables, distributions per variant, a sortable table of the
/// items with thumbnails, a view of each run and the failed runs. The page needs no server and no
/// network: its script, style, data and thumbnails are inline.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace inklearn::host::report {

struct ReportOptions {
  std::filesystem::path study_dir;  ///< a folder written by `inklearn bench`
  std::filesystem::path out;        ///< the page ("" = <study_dir>/report.html)
  /// Units (item x seed) whose thumbnails, stroke measures and figures are put into the page; the
  /// others' pictures are loaded from the run folders beside the page. Spread evenly over the
  /// study; the whole study when it has no more units than this.
  std::size_t inline_units = 200;
};

struct ReportResult {
  std::filesystem::path file;
  std::uintmax_t bytes = 0;
  double seconds = 0;
  std::vector<std::string> notes;  ///< what the page says is missing (runs not run, folders gone, ...)
};

/// Writes the page (to a temporary file, renamed when complete).
/// \throws DataError when `study_dir` is not a study folder (no study.resolved.json) or a file
/// cannot be read or written.
ReportResult write_report(const ReportOptions& options);

}  // namespace inklearn::host::report
