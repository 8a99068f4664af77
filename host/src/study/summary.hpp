#pragma once
// The summary of a finished study (docs/studies.md): the rows of runs.jsonl arranged per metric,
// variant and unit (item x seed), and summary.md / summary.csv / timings.csv written from them.
// Only metric values enter summary.md and summary.csv -- never times -- so a study that was
// interrupted and resumed gives the same summary as one that ran straight through.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/plan.hpp"

namespace inklearn::host::study {

/// The runs of a study arranged for the statistics.
struct Results {
  std::size_t units = 0;  ///< items x seeds; unit u = item (u / seeds) and seed (u % seeds)
  /// values[metric][variant][unit]; NaN when the run failed or the metric was unavailable.
  std::vector<std::vector<std::vector<double>>> values;
  /// The row of each run, [variant][unit] (null when it is not in runs.jsonl).
  std::vector<std::vector<const nlohmann::json*>> rows;
};

/// Arranges `rows` (runs.jsonl, file order) by the plan; the first row of a key wins and rows
/// of keys outside the plan are ignored.
Results arrange(const Plan& plan, const std::vector<nlohmann::json>& rows);

/// The values of metric `metric` of each of `variants` on the units where all of them are
/// available (paired values: out[j][k] is variants[j] on the k-th such unit).
std::vector<std::vector<double>> paired(const Results& r, std::size_t metric, const std::vector<std::size_t>& variants);

/// Writes summary.md, summary.csv and timings.csv into `out_dir`.
void write_summary(const Plan& plan, const Results& results, const std::filesystem::path& out_dir);

/// The claimed ordering (worst first): the study's `ordering`, else none (empty).
std::vector<std::size_t> ordering_chain(const Plan& plan);

}  // namespace inklearn::host::study
