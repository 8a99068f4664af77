// The summary's statistics for the page (see data.hpp): the rows of summary.csv, computed by the
// same functions (study_stats.hpp, study::paired) from the same arranged results.
#include <cmath>
#include <cstdio>
#include <string>

#include "inklearn/host/compare.hpp"
#include "inklearn/host/study_stats.hpp"
#include "report/data.hpp"

namespace inklearn::host::report {
namespace {

std::vector<double> available(const std::vector<double>& values) {
  std::vector<double> out;
  for (double v : values)
    if (!std::isnan(v)) out.push_back(v);
  return out;
}

nlohmann::json base_row(const char* section, const study::MetricSpec& m, const std::string& variant,
                        const std::string& versus) {
  nlohmann::json row = {{"section", section},
                        {"metric", m.id},
                        {"better", direction_name(m.direction)},
                        {"variant", variant},
                        {"versus", versus}};
  for (const char* k :
       {"n", "mean", "median", "q1", "q3", "iqr", "std", "min", "max", "share_better", "share_worse", "share_tied",
        "wilcoxon_statistic", "wilcoxon_p", "wilcoxon_method", "share_holds", "reference"})
    row[k] = nullptr;
  return row;
}

nlohmann::json reference_of(const study::Plan& plan, std::size_t v, std::size_t m) {
  if (!plan.study.contains("reference")) return nullptr;
  const nlohmann::json& values = plan.study["reference"]["values"];
  const std::string& name = plan.variants[v].name;
  if (!values.contains(name) || !values[name].contains(plan.metrics[m].id)) return nullptr;
  const nlohmann::json& x = values[name][plan.metrics[m].id];
  return x.is_number() ? page_number(x.get<double>()) : nlohmann::json();
}

std::string chain_text(const study::Plan& plan, const std::vector<std::size_t>& chain) {
  std::string s;
  for (std::size_t j = chain.size(); j-- > 0;) s += plan.variants[chain[j]].name + (j > 0 ? " ≥ " : "");
  return s;
}

void variant_rows(const StudyFolder& f, nlohmann::json& rows) {
  const study::Plan& plan = f.plan;
  for (std::size_t m = 0; m < plan.metrics.size(); ++m)
    for (std::size_t v = 0; v < plan.variants.size(); ++v) {
      nlohmann::json row = base_row("variant", plan.metrics[m], plan.variants[v].name, "");
      row["reference"] = reference_of(plan, v, m);
      const std::vector<double> vals = available(f.results.values[m][v]);
      row["n"] = vals.size();
      if (!vals.empty()) {
        const study::Describe d = study::describe(vals);
        row["mean"] = page_number(d.mean);
        row["median"] = page_number(d.median);
        row["q1"] = page_number(d.q1);
        row["q3"] = page_number(d.q3);
        row["iqr"] = page_number(d.iqr());
        row["std"] = page_number(d.std);
        row["min"] = page_number(d.min);
        row["max"] = page_number(d.max);
      }
      rows.push_back(row);
    }
}

void pair_rows(const StudyFolder& f, nlohmann::json& rows) {
  const study::Plan& plan = f.plan;
  for (std::size_t m = 0; m < plan.metrics.size(); ++m)
    for (std::size_t a = 0; a < plan.variants.size(); ++a)
      for (std::size_t b = a + 1; b < plan.variants.size(); ++b) {
        nlohmann::json row = base_row("pair", plan.metrics[m], plan.variants[a].name, plan.variants[b].name);
        const auto pv = study::paired(f.results, m, {a, b});
        const study::PairShares s = study::compare_pairs(pv[0], pv[1], plan.metrics[m].direction);
        row["n"] = s.n;
        if (s.n > 0) {
          row["share_better"] = page_number(s.a_better);
          row["share_worse"] = page_number(s.b_better);
          row["share_tied"] = page_number(s.tied);
          row["wilcoxon_statistic"] = page_number(s.test.statistic);
          if (s.test.n > 0) {
            row["wilcoxon_p"] = page_number(s.test.p_value);
            row["wilcoxon_method"] = s.test.exact ? "exact" : "normal";
          }
        }
        rows.push_back(row);
      }
}

// Ordering rows (as summary.csv) and the ordering section of summary.md: adjacent steps and the
// share of units where the chain holds on every available metric at once.
nlohmann::json ordering(const StudyFolder& f, nlohmann::json& rows) {
  const study::Plan& plan = f.plan;
  const std::vector<std::size_t> chain = study::ordering_chain(plan);
  if (chain.empty()) return nullptr;
  const std::size_t units = f.results.units;
  nlohmann::json names = nlohmann::json::array(), metrics = nlohmann::json::array();
  for (std::size_t v : chain) names.push_back(plan.variants[v].name);
  std::vector<std::size_t> every(units, 1), counted(units, 0);
  for (std::size_t m = 0; m < plan.metrics.size(); ++m) {
    const study::MetricSpec& spec = plan.metrics[m];
    const auto values = study::paired(f.results, m, chain);
    const std::size_t n = values.front().size();
    nlohmann::json entry = {
        {"metric", spec.id}, {"n", n}, {"share_holds", nullptr}, {"steps", nlohmann::json::array()}};
    if (n > 0) {
      const double share = study::ordering_share(values, spec.direction);
      entry["share_holds"] = page_number(share);
      for (std::size_t j = chain.size() - 1; j > 0; --j)  // best step first, as summary.md
        entry["steps"].push_back(
            {{"better", plan.variants[chain[j]].name},
             {"than", plan.variants[chain[j - 1]].name},
             {"share", page_number(study::ordering_share({values[j - 1], values[j]}, spec.direction))}});
      nlohmann::json row = base_row("ordering", spec, chain_text(plan, chain), "");
      row["n"] = n;
      row["share_holds"] = page_number(share);
      rows.push_back(row);
    }
    metrics.push_back(entry);
    for (std::size_t u = 0; u < units; ++u) {
      bool all = true, holds = true;
      for (std::size_t v : chain) all = all && !std::isnan(f.results.values[m][v][u]);
      if (!all) continue;
      for (std::size_t j = 1; j < chain.size(); ++j)
        holds = holds && study::at_least_as_good(f.results.values[m][chain[j]][u], f.results.values[m][chain[j - 1]][u],
                                                 spec.direction);
      counted[u] = 1;
      every[u] = every[u] && holds;
    }
  }
  std::size_t n = 0, holds = 0;
  for (std::size_t u = 0; u < units; ++u) {
    n += counted[u];
    holds += counted[u] && every[u];
  }
  return {{"chain", names},
          {"text", chain_text(plan, chain)},
          {"metrics", metrics},
          {"every_metric", {{"units", n}, {"holds", holds}}}};
}

}  // namespace

nlohmann::json page_number(double value, int digits) {
  if (std::isnan(value)) return nullptr;
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (digits <= 0) return value;
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, value);
  return std::stod(b);
}

nlohmann::json summary_data(const StudyFolder& folder) {
  nlohmann::json rows = nlohmann::json::array();
  const nlohmann::json order = ordering(folder, rows);
  variant_rows(folder, rows);
  pair_rows(folder, rows);
  nlohmann::json reference = nullptr;
  if (folder.plan.study.contains("reference")) reference = folder.plan.study["reference"];
  return {{"rows", rows}, {"ordering", order}, {"reference", reference}};
}

}  // namespace inklearn::host::report
