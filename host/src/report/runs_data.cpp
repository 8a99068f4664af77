// The study, its units and its runs for the page (see data.hpp).
#include <algorithm>
#include <map>
#include <set>
#include <system_error>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "io/for_each_index.hpp"
#include "report/data.hpp"
#include "report/images.hpp"

namespace inklearn::host::report {
namespace {

namespace fs = std::filesystem;

// Significant digits of the per-run values in the page (display, plots, sorting). The summary's
// statistics are computed in C++ at full precision and carried at full precision.
constexpr int kValueDigits = 9;

std::string relative_to(const fs::path& file, const fs::path& dir) {
  return file.lexically_relative(dir).generic_string();
}

// Units whose pictures and details go into the page: all, or `n` spread evenly.
std::vector<std::size_t> inline_units(std::size_t units, std::size_t n) {
  std::vector<std::size_t> out;
  if (units <= n) {
    for (std::size_t u = 0; u < units; ++u) out.push_back(u);
    return out;
  }
  for (std::size_t k = 0; k < n; ++k) out.push_back(k * units / n);
  return out;
}

nlohmann::json study_part(const StudyFolder& f) {
  const study::Plan& plan = f.plan;
  nlohmann::json variants = nlohmann::json::array(), metrics = nlohmann::json::array(),
                 configs = nlohmann::json::array();
  for (const auto& v : plan.variants) variants.push_back({{"name", v.name}, {"description", v.description}});
  for (const auto& m : plan.metrics)
    metrics.push_back({{"id", m.id},
                       {"name", m.name},
                       {"better", m.direction == MetricDirection::kHigherIsBetter ? "higher" : "lower"},
                       {"source", m.plugin ? "plugin" : "pipeline"}});
  for (const auto& v : f.resolved.at("variants")) configs.push_back(v.value("config", nlohmann::json()));
  return {{"name", plan.name},
          {"description", plan.study.value("description", std::string())},
          {"pipeline", f.resolved.value("pipeline", std::string())},
          {"data_dir", plan.data_dir.string()},
          {"created_utc", f.resolved.value("created_utc", std::string())},
          {"host", f.resolved.value("host", nlohmann::json::object())},
          {"items", plan.items.size()},
          {"seeds", plan.seeds},
          {"variants", variants},
          {"metrics", metrics},
          {"configs", configs}};
}

// The first run of unit u that finished and still has its folder.
const nlohmann::json* first_ok(const StudyFolder& f, std::size_t u, std::size_t* variant) {
  for (std::size_t v = 0; v < f.plan.variants.size(); ++v)
    if (f.states[v][u] == RunState::kOk) {
      if (variant != nullptr) *variant = v;
      return f.results.rows[v][u];
    }
  return nullptr;
}

nlohmann::json read_json_or_null(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return nullptr;
  try {
    return read_json_file(file.string());
  } catch (const Error&) {
    return nullptr;
  }
}

nlohmann::json units_part(const StudyFolder& f) {
  nlohmann::json item = nlohmann::json::array(), label = nlohmann::json::array(), seed = nlohmann::json::array(),
                 strokes = nlohmann::json::array();
  for (std::size_t u = 0; u < f.results.units; ++u) {
    item.push_back(f.item_of(u).key);
    label.push_back(f.item_of(u).label);
    seed.push_back(f.seed_of(u));
    std::size_t v = 0;
    nlohmann::json n = nullptr;
    if (first_ok(f, u, &v) != nullptr) {
      const nlohmann::json s = read_json_or_null(f.dir / f.run_folder(v, u) / "summary.json");
      if (s.is_object() && s.contains("strokes") && s["strokes"].is_object()) n = s["strokes"].value("extracted", 0);
    }
    strokes.push_back(n);
  }
  return {{"item", item}, {"label", label}, {"seed", seed}, {"strokes", strokes}};
}

// Where a run's demonstration and result pictures are, relative to its folder ("{item}" stands
// for the item key), from the pipeline's adapter reading one finished run.
nlohmann::json image_names(const StudyFolder& f) {
  nlohmann::json names = {{"demonstration", nullptr}, {"result", nullptr}};
  for (std::size_t u = 0; u < f.results.units; ++u) {
    std::size_t v = 0;
    if (first_ok(f, u, &v) == nullptr) continue;
    const fs::path dir = f.dir / f.run_folder(v, u);
    try {
      const study::RunReport r = f.adapter->read_report(dir, f.item_of(u));
      auto name = [&](const fs::path& p) -> nlohmann::json {
        if (p.empty()) return nullptr;
        std::string s = relative_to(p, dir);
        const std::string key = f.item_of(u).key;
        for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + 6))
          s.replace(at, key.size(), "{item}");
        return s;
      };
      names = {{"demonstration", name(r.demonstration)}, {"result", name(r.result)}};
      return names;
    } catch (const Error&) {
      continue;
    }
  }
  return names;
}

fs::path image_path(const nlohmann::json& name, const fs::path& run_dir, const std::string& item) {
  if (!name.is_string()) return {};
  std::string s = name.get<std::string>();
  for (std::size_t at = s.find("{item}"); at != std::string::npos; at = s.find("{item}", at)) s.replace(at, 6, item);
  return run_dir / s;
}

// Stroke-level measures of a run (character runs: strokes/NN/stroke.json).
nlohmann::json stroke_measures(const fs::path& run_dir) {
  nlohmann::json out = nlohmann::json::array();
  std::error_code ec;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(run_dir / "strokes", ec))
    if (fs::is_regular_file(e.path() / "stroke.json", ec)) files.push_back(e.path() / "stroke.json");
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    const nlohmann::json s = read_json_or_null(file);
    if (!s.is_object()) continue;
    const nlohmann::json none, obj = nlohmann::json::object();
    const nlohmann::json dmp = s.value("dmp", obj), gen = s.value("generalised", obj), dev = s.value("deviation", none);
    out.push_back({{"stroke", s.value("stroke", none)},
                   {"samples", s.value("samples", none)},
                   {"length", s.value("length", none)},
                   {"components", s.value("components", none)},
                   {"curved_components", s.value("curved_components", none)},
                   {"dmp_relative_error", dmp.value("relative_error", none)},
                   {"dmp_end_error", dmp.value("end_error", none)},
                   {"deviation_filled_steps", dev.is_object() ? dev.value("filled_steps", none) : none},
                   {"generalised_start_error", gen.value("start_error", none)},
                   {"generalised_end_error", gen.value("end_error", none)}});
  }
  return out;
}

// Every PNG of a run folder (relative names, sorted), pipeline figures included.
std::vector<std::string> run_pictures(const fs::path& run_dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(run_dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->path().extension() == ".png") out.push_back(relative_to(it->path(), run_dir));
  std::sort(out.begin(), out.end());
  return out;
}

// values[metric][variant][unit], rounded for the page.
nlohmann::json values_part(const StudyFolder& f) {
  nlohmann::json values = nlohmann::json::array();
  for (const auto& per_metric : f.results.values) {
    nlohmann::json per_variant = nlohmann::json::array();
    for (const auto& column : per_metric) {
      nlohmann::json col = nlohmann::json::array();
      for (double x : column) col.push_back(page_number(x, kValueDigits));
      per_variant.push_back(col);
    }
    values.push_back(per_variant);
  }
  return values;
}

// state[variant][unit], the counts of each state, the errors of failed runs and the reasons of
// unavailable metrics (with the number of runs).
void states_part(const StudyFolder& f, nlohmann::json& out) {
  nlohmann::json state = nlohmann::json::array(), errors = nlohmann::json::array();
  std::map<std::pair<std::string, std::string>, std::size_t> reasons;
  std::size_t counts[4] = {0, 0, 0, 0};
  for (std::size_t v = 0; v < f.plan.variants.size(); ++v) {
    nlohmann::json col = nlohmann::json::array();
    for (std::size_t u = 0; u < f.results.units; ++u) {
      col.push_back(static_cast<int>(f.states[v][u]));
      ++counts[static_cast<int>(f.states[v][u])];
      const nlohmann::json* row = f.results.rows[v][u];
      if (row == nullptr) continue;
      if (f.states[v][u] == RunState::kFailed)
        errors.push_back({{"v", v}, {"u", u}, {"error", row->value("error", std::string("(no error recorded)"))}});
      else if (row->contains("unavailable"))
        for (const auto& [id, reason] : (*row)["unavailable"].items()) ++reasons[{id, reason.get<std::string>()}];
    }
    state.push_back(col);
  }
  nlohmann::json unavailable = nlohmann::json::array();
  for (const auto& [key, n] : reasons)
    unavailable.push_back({{"metric", key.first}, {"reason", key.second}, {"runs", n}});
  out["state"] = state;
  out["errors"] = errors;
  out["unavailable"] = unavailable;
  out["status"] = {{"ok", counts[0]},
                   {"failed", counts[1]},
                   {"not_run", counts[2]},
                   {"folder_missing", counts[3]},
                   {"summary_written", f.summary_written},
                   {"notes", f.notes}};
}

// Thumbnails of the chosen units: [demonstration, result of each variant] ("" = none).
nlohmann::json thumbs_part(const StudyFolder& f, const std::vector<std::size_t>& chosen, const nlohmann::json& names,
                           int px) {
  const bool gray = f.resolved.value("pipeline", std::string()) == "character";
  std::vector<nlohmann::json> per_unit(chosen.size());
  for_each_index(chosen.size(), [&](std::size_t k) {
    const std::size_t u = chosen[k];
    nlohmann::json t = nlohmann::json::array();
    std::size_t v0 = 0;
    const bool any = first_ok(f, u, &v0) != nullptr;
    const std::string& key = f.item_of(u).key;
    t.push_back(any ? thumbnail_uri(image_path(names["demonstration"], f.dir / f.run_folder(v0, u), key), px, gray)
                    : "");
    for (std::size_t v = 0; v < f.plan.variants.size(); ++v)
      t.push_back(f.states[v][u] == RunState::kOk
                      ? thumbnail_uri(image_path(names["result"], f.dir / f.run_folder(v, u), key), px, gray)
                      : "");
    per_unit[k] = std::move(t);
  });
  nlohmann::json thumbs = nlohmann::json::object();
  for (std::size_t k = 0; k < chosen.size(); ++k) thumbs[std::to_string(chosen[k])] = std::move(per_unit[k]);
  return thumbs;
}

// The details of the chosen units' finished runs: stages, summary.json, stroke measures and
// pictures (inline while the figure budget lasts; the runs with the pipeline's figures first).
nlohmann::json details_part(const StudyFolder& f, const std::vector<std::size_t>& chosen, std::uintmax_t budget) {
  std::vector<std::pair<std::size_t, std::size_t>> order;
  std::error_code ec;
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t u : chosen)
      for (std::size_t v = 0; v < f.plan.variants.size(); ++v) {
        const bool has_figures = fs::is_directory(f.dir / f.run_folder(v, u) / "figures", ec);
        if (f.states[v][u] == RunState::kOk && has_figures == (pass == 0)) order.emplace_back(v, u);
      }
  std::vector<nlohmann::json> summaries(order.size()), strokes(order.size());
  for_each_index(order.size(), [&](std::size_t k) {
    const fs::path dir = f.dir / f.run_folder(order[k].first, order[k].second);
    summaries[k] = read_json_or_null(dir / "summary.json");
    strokes[k] = stroke_measures(dir);
  });
  nlohmann::json details = nlohmann::json::object();
  std::uintmax_t used = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto [v, u] = order[k];
    const fs::path dir = f.dir / f.run_folder(v, u);
    const nlohmann::json* row = f.results.rows[v][u];
    nlohmann::json pictures = nlohmann::json::array();
    for (const auto& name : run_pictures(dir)) {
      const std::uintmax_t size = fs::file_size(dir / name, ec);
      const bool fits = !ec && used + size <= budget;
      if (fits) used += size;
      pictures.push_back({{"name", name}, {"uri", fits ? nlohmann::json(png_file_uri(dir / name)) : nlohmann::json()}});
    }
    details[std::to_string(v) + "," + std::to_string(u)] = {{"stages", row->value("stages", nlohmann::json::object())},
                                                            {"seconds", row->value("seconds", nlohmann::json())},
                                                            {"summary", std::move(summaries[k])},
                                                            {"strokes", std::move(strokes[k])},
                                                            {"pictures", pictures}};
  }
  return details;
}

}  // namespace

nlohmann::json runs_data(const StudyFolder& f, const RunsDataOptions& o) {
  const std::vector<std::size_t> chosen = inline_units(f.results.units, o.inline_units);
  const nlohmann::json names = image_names(f);
  nlohmann::json out = {{"study", study_part(f)},
                        {"units", units_part(f)},
                        {"values", values_part(f)},
                        {"images", names},
                        {"link_base", o.link_base.generic_string()},
                        {"thumb_px", o.thumbnail_px},
                        {"inline_units", chosen},
                        {"thumbs", thumbs_part(f, chosen, names, o.thumbnail_px)},
                        {"details", details_part(f, chosen, o.figure_budget_bytes)}};
  states_part(f, out);
  return out;
}

}  // namespace inklearn::host::report
