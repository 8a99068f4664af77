// summary.md, summary.csv and timings.csv of a study (see summary.hpp).
#include "study/summary.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/compare.hpp"
#include "inklearn/host/csv.hpp"
#include "inklearn/host/study_runs.hpp"
#include "inklearn/host/study_stats.hpp"

namespace inklearn::host::study {
namespace {

namespace fs = std::filesystem;

// Markdown number: 4 decimals (the paper's precision), 1 decimal from 1000 on.
std::string fmt(double v) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[64];
  std::snprintf(b, sizeof b, std::fabs(v) >= 1000.0 ? "%.1f" : "%.4f", v);
  return b;
}

std::string pct(double share) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f %%", 100.0 * share);
  return b;
}

std::string p_text(const Wilcoxon& w) {
  if (w.n == 0) return "n/a (no differences)";
  char b[64];
  std::snprintf(b, sizeof b, w.p_value < 1e-4 ? "%.1e" : "%.4f", w.p_value);
  return std::string(b) + (w.exact ? " (exact)" : " (normal approx.)");
}

std::string csv_number(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return format_number(v);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

const char* arrow(const MetricSpec& m) { return m.direction == MetricDirection::kHigherIsBetter ? "↑" : "↓"; }

std::vector<double> available(const std::vector<double>& values) {
  std::vector<double> out;
  for (double v : values)
    if (!std::isnan(v)) out.push_back(v);
  return out;
}

void atomic_write(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out.flush()) throw DataError(tmp.string() + ": cannot write the file (disk full?)");
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) throw DataError(file.string() + ": cannot write the file (" + ec.message() + ")");
}

std::string chain_text(const Plan& plan, const std::vector<std::size_t>& chain) {
  std::string s;
  for (std::size_t j = chain.size(); j-- > 0;) s += plan.variants[chain[j]].name + (j > 0 ? " ≥ " : "");
  return s;
}

struct Writer {
  const Plan& plan;
  const Results& r;
  std::ostringstream md, csv;

  void header() {
    std::size_t ok = 0, failed = 0, missing = 0;
    for (const auto& per_variant : r.rows)
      for (const auto* row : per_variant) {
        if (row == nullptr)
          ++missing;
        else
          ((*row)["status"] == "ok" ? ok : failed) += 1;
      }
    md << "# Study " << plan.name << "\n\n";
    if (plan.study.contains("description")) md << plan.study["description"].get<std::string>() << "\n\n";
    md << "- pipeline: `" << plan.pipeline->name() << "`, data: `" << plan.data_dir.string() << "`\n"
       << "- items: " << plan.items.size() << ", seeds: " << plan.seeds.size() << " (";
    for (std::size_t s = 0; s < plan.seeds.size(); ++s) md << (s ? ", " : "") << plan.seeds[s];
    md << "), variants: " << plan.variants.size() << "\n- runs: " << ok << " ok, " << failed << " failed";
    if (missing > 0) md << ", " << missing << " not run";
    md << "\n\n| variant | description |\n|---|---|\n";
    for (const auto& v : plan.variants) md << "| " << v.name << " | " << v.description << " |\n";
    md << "\n";
    csv << "section,metric,better,variant,versus,n,mean,median,q1,q3,iqr,std,min,max,share_better,share_worse,"
           "share_tied,wilcoxon_statistic,wilcoxon_p,wilcoxon_method,share_holds,reference\n";
  }

  void per_variant() {
    md << "## Per variant\n\nmedian, interquartile range (IQR = q3 − q1) and mean ± standard deviation over the "
       << r.units << " units (item × seed) where the metric is available.\n\n";
    for (std::size_t m = 0; m < plan.metrics.size(); ++m) {
      const MetricSpec& spec = plan.metrics[m];
      md << "### " << spec.name << " " << arrow(spec) << " (" << direction_name(spec.direction) << " is better)\n\n"
         << "| variant | n | median | IQR (q1 – q3) | mean | std | min | max |\n|---|---|---|---|---|---|---|---|\n";
      for (std::size_t v = 0; v < plan.variants.size(); ++v) {
        const std::vector<double> vals = available(r.values[m][v]);
        const std::string name = plan.variants[v].name;
        const std::string ref = reference(v, m);
        if (vals.empty()) {
          md << "| " << name << " | 0 | n/a | | | | | |\n";
          csv << "variant," << spec.id << "," << direction_name(spec.direction) << "," << csv_field(name) << ",,0"
              << std::string(16, ',') << ref << "\n";
          continue;
        }
        const Describe d = describe(vals);
        md << "| " << name << " | " << d.n << " | " << fmt(d.median) << " | " << fmt(d.iqr()) << " (" << fmt(d.q1)
           << " – " << fmt(d.q3) << ") | " << fmt(d.mean) << " | " << fmt(d.std) << " | " << fmt(d.min) << " | "
           << fmt(d.max) << " |\n";
        csv << "variant," << spec.id << "," << direction_name(spec.direction) << "," << csv_field(name) << ",," << d.n
            << "," << csv_number(d.mean) << "," << csv_number(d.median) << "," << csv_number(d.q1) << ","
            << csv_number(d.q3) << "," << csv_number(d.iqr()) << "," << csv_number(d.std) << "," << csv_number(d.min)
            << "," << csv_number(d.max) << std::string(8, ',') << ref << "\n";
      }
      md << "\n";
    }
  }

  // The reference figure of variant v on metric m as CSV text ("" when none).
  std::string reference(std::size_t v, std::size_t m) const {
    if (!plan.study.contains("reference")) return "";
    const nlohmann::json& values = plan.study["reference"]["values"];
    const std::string& name = plan.variants[v].name;
    if (!values.contains(name) || !values[name].contains(plan.metrics[m].id)) return "";
    const nlohmann::json& x = values[name][plan.metrics[m].id];
    return x.is_number() ? csv_number(x.get<double>()) : "";
  }

  void beside_reference() {
    if (!plan.study.contains("reference")) return;
    const nlohmann::json& ref = plan.study["reference"];
    md << "## Beside " << ref["source"].get<std::string>() << "\n\n"
       << (r.units == 1 ? "This study's value" : "This study's median over the units")
       << " (\"here\") next to the published figure.\n\n| metric |";
    for (const auto& v : plan.variants) md << " " << v.name << " here | " << v.name << " published |";
    md << "\n|---|";
    for (std::size_t v = 0; v < plan.variants.size(); ++v) md << "---|---|";
    md << "\n";
    for (std::size_t m = 0; m < plan.metrics.size(); ++m) {
      const MetricSpec& spec = plan.metrics[m];
      md << "| " << spec.name << arrow(spec) << " |";
      for (std::size_t v = 0; v < plan.variants.size(); ++v) {
        const std::vector<double> vals = available(r.values[m][v]);
        md << " " << (vals.empty() ? "unavailable" : fmt(describe(vals).median)) << " |";
        const std::string published = reference(v, m);
        md << " " << (published.empty() ? "—" : fmt(std::stod(published))) << " |";
      }
      md << "\n";
    }
    md << "\n";
  }

  void pairs() {
    if (plan.variants.size() < 2) return;
    md << "## Pairwise\n\nShare of units where each variant is strictly better (in the metric's direction), and "
          "the two-sided Wilcoxon signed-rank p-value of the paired differences.\n\n";
    for (std::size_t m = 0; m < plan.metrics.size(); ++m) {
      const MetricSpec& spec = plan.metrics[m];
      md << "### " << spec.name << " " << arrow(spec)
         << "\n\n| A vs B | n | A better | B better | tied | Wilcoxon p |\n"
         << "|---|---|---|---|---|---|\n";
      for (std::size_t a = 0; a < plan.variants.size(); ++a)
        for (std::size_t b = a + 1; b < plan.variants.size(); ++b) {
          const auto pv = paired(r, m, {a, b});
          const PairShares s = compare_pairs(pv[0], pv[1], spec.direction);
          const std::string na = plan.variants[a].name, nb = plan.variants[b].name;
          md << "| " << na << " vs " << nb << " | " << s.n << " | " << (s.n ? pct(s.a_better) : "n/a") << " | "
             << (s.n ? pct(s.b_better) : "n/a") << " | " << (s.n ? pct(s.tied) : "n/a") << " | " << p_text(s.test)
             << " |\n";
          csv << "pair," << spec.id << "," << direction_name(spec.direction) << "," << csv_field(na) << ","
              << csv_field(nb) << "," << s.n << std::string(9, ',');
          if (s.n > 0)
            csv << csv_number(s.a_better) << "," << csv_number(s.b_better) << "," << csv_number(s.tied) << ","
                << csv_number(s.test.statistic) << "," << (s.test.n ? csv_number(s.test.p_value) : "") << ","
                << (s.test.n ? (s.test.exact ? "exact" : "normal") : "") << ",,\n";
          else
            csv << ",,,,,,,\n";
        }
      md << "\n";
    }
  }

  void ordering() {
    const std::vector<std::size_t> chain = ordering_chain(plan);
    if (chain.empty()) return;
    md << "## Claimed ordering: " << chain_text(plan, chain) << "\n\nShare of units where each variant is at least "
       << "as good as the one after it (in the metric's direction).\n\n| metric | n | whole chain |";
    for (std::size_t j = chain.size() - 1; j > 0; --j)
      md << " " << plan.variants[chain[j]].name << " ≥ " << plan.variants[chain[j - 1]].name << " |";
    md << "\n|---|---|---|";
    for (std::size_t j = 1; j < chain.size(); ++j) md << "---|";
    md << "\n";
    std::vector<std::size_t> every_unit(r.units, 1), counted(r.units, 0);
    for (std::size_t m = 0; m < plan.metrics.size(); ++m) {
      const MetricSpec& spec = plan.metrics[m];
      const auto values = paired(r, m, chain);
      const std::size_t n = values.front().size();
      md << "| " << spec.name << arrow(spec) << " | " << n << " | ";
      if (n == 0) {
        md << "unavailable |";
        for (std::size_t j = 1; j < chain.size(); ++j) md << " |";
        md << "\n";
        continue;
      }
      const double share = ordering_share(values, spec.direction);
      md << (n == 1 ? (share == 1.0 ? "holds" : "does not hold") : pct(share)) << " |";
      for (std::size_t j = chain.size() - 1; j > 0; --j) {
        const double s = ordering_share({values[j - 1], values[j]}, spec.direction);
        md << " " << (n == 1 ? (s == 1.0 ? "yes" : "no") : pct(s)) << " |";
      }
      md << "\n";
      csv << "ordering," << spec.id << "," << direction_name(spec.direction) << ","
          << csv_field(chain_text(plan, chain)) << ",," << n << std::string(15, ',') << csv_number(share) << ",\n";
      for (std::size_t u = 0; u < r.units; ++u) {
        bool all = true, holds = true;
        for (std::size_t j = 0; j < chain.size(); ++j) all = all && !std::isnan(r.values[m][chain[j]][u]);
        if (!all) continue;
        for (std::size_t j = 1; j < chain.size(); ++j)
          holds = holds && at_least_as_good(r.values[m][chain[j]][u], r.values[m][chain[j - 1]][u], spec.direction);
        counted[u] = 1;
        every_unit[u] = every_unit[u] && holds;
      }
    }
    std::size_t units = 0, holds = 0;
    for (std::size_t u = 0; u < r.units; ++u) {
      units += counted[u];
      holds += counted[u] && every_unit[u];
    }
    md << "\nOn every available metric at once: " << holds << " of " << units << " units"
       << (units ? " (" + pct(static_cast<double>(holds) / static_cast<double>(units)) + ")" : "") << ".\n\n";
  }

  void problems() {
    std::map<std::string, std::map<std::string, std::size_t>> reasons;  // metric -> reason -> runs
    std::vector<const nlohmann::json*> failed;
    for (const auto& per_variant : r.rows)
      for (const auto* row : per_variant) {
        if (row == nullptr) continue;
        if ((*row)["status"] == "failed")
          failed.push_back(row);
        else
          for (const auto& [id, reason] : (*row)["unavailable"].items()) ++reasons[id][reason.get<std::string>()];
      }
    if (!reasons.empty()) {
      md << "## Unavailable metrics\n\n| metric | runs | reason |\n|---|---|---|\n";
      for (const auto& [id, by_reason] : reasons)
        for (const auto& [reason, n] : by_reason) md << "| " << id << " | " << n << " | " << reason << " |\n";
      md << "\n";
    }
    if (!failed.empty()) {
      md << "## Failed runs\n\n| item | variant | seed | error |\n|---|---|---|---|\n";
      for (const auto* row : failed)
        md << "| " << (*row)["label"].get<std::string>() << " | " << (*row)["variant"].get<std::string>() << " | "
           << (*row)["seed"] << " | " << (*row)["error"].get<std::string>() << " |\n";
      md << "\n";
    }
  }
};

// timings.csv: per variant and stage, mean and median seconds over the ok runs.
std::string timings(const Plan& plan, const Results& r) {
  std::ostringstream out;
  out << "variant,stage,runs,mean_s,median_s,total_s\n";
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    std::map<std::string, std::vector<double>> stages;
    for (const auto* row : r.rows[v])
      if (row != nullptr && (*row)["status"] == "ok") {
        for (const auto& [stage, s] : (*row)["stages"].items()) stages[stage].push_back(s.get<double>());
        stages["wall"].push_back((*row)["seconds"].get<double>());
      }
    for (const auto& [stage, values] : stages) {
      const Describe d = describe(values);
      out << csv_field(plan.variants[v].name) << "," << stage << "," << d.n << "," << csv_number(d.mean) << ","
          << csv_number(d.median) << "," << csv_number(d.mean * static_cast<double>(d.n)) << "\n";
    }
  }
  return out.str();
}

}  // namespace

std::vector<std::vector<double>> paired(const Results& r, std::size_t metric,
                                        const std::vector<std::size_t>& variants) {
  std::vector<std::vector<double>> out(variants.size());
  for (std::size_t u = 0; u < r.units; ++u) {
    bool all = true;
    for (std::size_t v : variants) all = all && !std::isnan(r.values[metric][v][u]);
    if (!all) continue;
    for (std::size_t j = 0; j < variants.size(); ++j) out[j].push_back(r.values[metric][variants[j]][u]);
  }
  return out;
}

std::vector<std::size_t> ordering_chain(const Plan& plan) {
  std::vector<std::size_t> chain;
  if (plan.study.contains("ordering"))
    for (const auto& name : plan.study["ordering"]) chain.push_back(plan.variant_index(name.get<std::string>()));
  return chain;
}

Results arrange(const Plan& plan, const std::vector<nlohmann::json>& rows) {
  Results r;
  const std::size_t seeds = plan.seeds.size();
  r.units = plan.items.size() * seeds;
  r.rows.assign(plan.variants.size(), std::vector<const nlohmann::json*>(r.units, nullptr));
  std::map<std::string, std::size_t> item_of, seed_of;
  for (std::size_t i = 0; i < plan.items.size(); ++i) item_of[plan.items[i].key] = i;
  for (std::size_t s = 0; s < seeds; ++s) seed_of[std::to_string(plan.seeds[s])] = s;
  for (const auto& row : rows) {
    const RunKey key = run_key(row);
    const auto item = item_of.find(key.item);
    const auto seed = seed_of.find(std::to_string(key.seed));
    std::size_t v = plan.variants.size();
    for (std::size_t k = 0; k < plan.variants.size(); ++k)
      if (plan.variants[k].name == key.variant) v = k;
    if (item == item_of.end() || seed == seed_of.end() || v == plan.variants.size()) continue;
    const std::size_t u = item->second * seeds + seed->second;
    if (r.rows[v][u] == nullptr) r.rows[v][u] = &row;
  }
  r.values.assign(plan.metrics.size(),
                  std::vector<std::vector<double>>(plan.variants.size(), std::vector<double>(r.units, std::nan(""))));
  for (std::size_t v = 0; v < plan.variants.size(); ++v)
    for (std::size_t u = 0; u < r.units; ++u) {
      const nlohmann::json* row = r.rows[v][u];
      if (row == nullptr || (*row)["status"] != "ok") continue;
      for (std::size_t m = 0; m < plan.metrics.size(); ++m) {
        const nlohmann::json& metrics = (*row)["metrics"];
        if (metrics.contains(plan.metrics[m].id))
          r.values[m][v][u] = metric_value_from_json(metrics[plan.metrics[m].id]);
      }
    }
  return r;
}

void write_summary(const Plan& plan, const Results& results, const fs::path& out_dir) {
  Writer w{plan, results, {}, {}};
  w.header();
  w.beside_reference();
  w.ordering();
  w.per_variant();
  w.pairs();
  w.problems();
  atomic_write(out_dir / "summary.md", w.md.str());
  atomic_write(out_dir / "summary.csv", w.csv.str());
  atomic_write(out_dir / "timings.csv", timings(plan, results));
}

}  // namespace inklearn::host::study
