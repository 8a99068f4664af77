#pragma once
// The data the report page is drawn from (docs/report.md, "Embedded data"): one JSON document put
// into the page, computed from the study folder with the summary's own statistics, so the page
// shows the numbers of summary.md / summary.csv.
#include <cstddef>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "report/folder.hpp"

namespace inklearn::host::report {

/// The summary's statistics: `rows` with the fields of summary.csv (one object per CSV row, the
/// same sections, numbers at full precision, "inf"/"-inf" for infinities, null for empty
/// fields), and `ordering` with the adjacent steps and the every-metric count of summary.md.
nlohmann::json summary_data(const StudyFolder& folder);

struct RunsDataOptions {
  std::size_t inline_units = 200;
  int thumbnail_px = 96;
  std::uintmax_t figure_budget_bytes = 2u << 20;  ///< full-size run pictures put into the page
  std::filesystem::path link_base;                ///< the study folder relative to the page
};

/// The study, its units and runs: per-unit values, states, errors, strokes, thumbnails and the
/// run details of the inline units.
nlohmann::json runs_data(const StudyFolder& folder, const RunsDataOptions& options);

/// A metric value for the page: null for NaN, "inf"/"-inf", else the number (rounded to
/// `digits` significant digits when digits > 0).
nlohmann::json page_number(double value, int digits = 0);

}  // namespace inklearn::host::report
