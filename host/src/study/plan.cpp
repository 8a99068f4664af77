// Loading and checking a study (see plan.hpp).
#include "study/plan.hpp"

#include <algorithm>
#include <cctype>
#include <map>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/glyph/package.hpp"
#include "inklearn/host/compare.hpp"
#include "inklearn/host/schemas.hpp"
#include "inklearn/host/study.hpp"
#include "io/for_each_index.hpp"

namespace inklearn::host::study {
namespace {

namespace fs = std::filesystem;

// Everything make_plan needs while it checks, with the study file for error messages.
struct Checker {
  fs::path file;
  [[noreturn]] void fail(const std::string& pointer, const std::string& what) const {
    throw ConfigError(file.string() + ": " + pointer + ": " + what);
  }
};

std::string name_from_stem(const fs::path& file) {
  std::string name = file.stem().string();
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '_' && ch != '-') ch = '-';
  if (name.empty() || !std::isalnum(static_cast<unsigned char>(name.front()))) name = "study" + name;
  return name.substr(0, 80);
}

std::string list_text(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

// The base config document and the file/folder its relative paths refer to.
struct Base {
  nlohmann::json document;
  fs::path file, dir;
};

Base load_base(const nlohmann::json& base, const fs::path& study_file, const Checker& check) {
  if (base.is_object()) return {base, study_file, study_file.parent_path()};
  const fs::path path = study_file.parent_path() / base.get<std::string>();
  try {
    LoadedConfig c = load_config(path);
    return {c.document, c.file, c.dir};
  } catch (const ConfigError& e) {
    check.fail("/base", e.what());
  }
}

// Merges the patch chain of variant i (its base variants' patches first); detects cycles.
const nlohmann::json& variant_config(std::size_t i, const nlohmann::json& variants, const nlohmann::json& base,
                                     std::vector<int>& state, std::vector<nlohmann::json>& done, const Checker& check) {
  if (state[i] == 2) return done[i];
  const std::string where = "/variants/" + std::to_string(i);
  if (state[i] == 1) check.fail(where + "/base", "the variants' bases form a cycle");
  state[i] = 1;
  const nlohmann::json& v = variants[i];
  nlohmann::json start = base;
  if (v.contains("base")) {
    const std::string parent = v["base"].get<std::string>();
    std::size_t j = 0;
    while (j < variants.size() && variants[j]["name"] != parent) ++j;
    if (j == variants.size()) {
      std::vector<std::string> names;
      for (const auto& w : variants) names.push_back(w["name"].get<std::string>());
      check.fail(where + "/base", "unknown variant '" + parent + "'; variants: " + list_text(names));
    }
    start = variant_config(j, variants, base, state, done, check);
  }
  done[i] = merge_patch(std::move(start), v.value("patch", nlohmann::json::object()));
  state[i] = 2;
  return done[i];
}

std::vector<Variant> make_variants(const nlohmann::json& study, const Base& base, const Checker& check) {
  const nlohmann::json& vs = study.at("variants");
  for (std::size_t i = 0; i < vs.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (vs[i]["name"] == vs[j]["name"])
        check.fail("/variants/" + std::to_string(i) + "/name", "duplicate variant name '" +
                                                                   vs[i]["name"].get<std::string>() +
                                                                   "' (also /variants/" + std::to_string(j) + ")");
  std::vector<int> state(vs.size(), 0);
  std::vector<nlohmann::json> done(vs.size());
  std::vector<Variant> out;
  for (std::size_t i = 0; i < vs.size(); ++i)
    out.push_back({vs[i]["name"].get<std::string>(), vs[i].value("description", ""),
                   variant_config(i, vs, base.document, state, done, check)});
  return out;
}

std::vector<Item> make_items(const nlohmann::json& items, const PipelineAdapter& adapter, const fs::path& data_dir,
                             const std::string& data_pointer, const fs::path& study_dir, const Checker& check) {
  std::vector<Item> out;
  if (items.is_string()) {  // "all"
    try {
      out = adapter.list_items(data_dir);
    } catch (const DataError& e) {
      check.fail(data_pointer, e.what());
    }
    return out;
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string where = "/items/" + std::to_string(i);
    try {
      out.push_back(adapter.find_item(items[i].get<std::string>(), data_dir, study_dir));
    } catch (const DataError& e) {
      try {  // a folder without any item is the folder's fault, not the item's
        adapter.list_items(data_dir);
      } catch (const DataError& folder) {
        check.fail(data_pointer, folder.what());
      }
      check.fail(where, e.what());
    }
    for (std::size_t j = 0; j + 1 < out.size(); ++j)
      if (out[j].key == out.back().key)
        check.fail(where, "the same item as /items/" + std::to_string(j) + " (" + out[j].key + ")");
  }
  return out;
}

std::vector<MetricSpec> make_metrics(const nlohmann::json& study, const PipelineAdapter& adapter,
                                     const PluginRegistry& registry, const Checker& check) {
  const std::vector<std::string> plugins = metric_plugin_ids(registry);
  const std::vector<ReportedMetric> reported_metrics = adapter.reported_metrics();  // a value: keep it
  std::vector<std::string> reported;
  for (const auto& r : reported_metrics) reported.push_back(r.id);
  std::vector<MetricSpec> out;
  const nlohmann::json& params = study.at("metric_params");
  const nlohmann::json& ids = study.at("metrics");
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::string id = ids[i].get<std::string>();
    const std::string where = "/metrics/" + std::to_string(i);
    const auto rep = std::find(reported.begin(), reported.end(), id);
    if (rep != reported.end()) {
      const ReportedMetric& m = reported_metrics[static_cast<std::size_t>(rep - reported.begin())];
      out.push_back({id, id, m.direction, false, "", nullptr});
      continue;
    }
    if (std::find(plugins.begin(), plugins.end(), id) == plugins.end())
      check.fail(where, "unknown metric '" + id + "'; metric plugins: " + list_text(plugins) + "; reported by the " +
                            adapter.pipeline() + " pipeline: " + list_text(reported));
    if (!adapter.gives_images())
      check.fail(where, "metric plugin '" + id + "' compares images, but runs of the " + adapter.pipeline() +
                            " pipeline give none; its metrics: " + list_text(reported));
    const nlohmann::json p = params.value(id, nlohmann::json::object());
    const auto metric = registry.create_as<Metric>(id, p, "/metric_params/" + id);
    const PluginDescriptor& d = *metric->descriptor();
    out.push_back({id, metric->name(), metric->direction(), true, d.version,
                   Params::resolve(ParamTable{d.params, d.n_params}, p, "/metric_params/" + id).json()});
  }
  for (const auto& [id, _] : params.items())
    if (std::none_of(out.begin(), out.end(), [&](const MetricSpec& m) { return m.plugin && m.id == id; }))
      check.fail("/metric_params/" + id, "'" + id + "' is not a metric plugin of this study's metrics");
  return out;
}

void check_names(const Plan& plan, const Checker& check) {
  const nlohmann::json& s = plan.study;
  if (s.contains("ordering"))
    for (std::size_t i = 0; i < s["ordering"].size(); ++i) {
      const std::string name = s["ordering"][i].get<std::string>();
      if (std::none_of(plan.variants.begin(), plan.variants.end(), [&](const Variant& v) { return v.name == name; }))
        check.fail("/ordering/" + std::to_string(i), "unknown variant '" + name + "'");
    }
  if (!s.contains("reference")) return;
  for (const auto& [variant, values] : s["reference"]["values"].items()) {
    if (std::none_of(plan.variants.begin(), plan.variants.end(), [&](const Variant& v) { return v.name == variant; }))
      check.fail("/reference/values/" + variant, "unknown variant '" + variant + "'");
    for (const auto& [metric, _] : values.items())
      if (std::none_of(plan.metrics.begin(), plan.metrics.end(), [&](const MetricSpec& m) { return m.id == metric; }))
        check.fail("/reference/values/" + variant + "/" + metric, "'" + metric + "' is not one of the study's metrics");
  }
}

// The index of the study item a figure names. With --data the folder may lack it: then none.
std::optional<std::size_t> figure_item(const Plan& plan, const std::string& spec, const fs::path& study_dir,
                                       const std::string& where, bool data_override, const Checker& check) {
  std::string key;
  try {
    key = plan.adapter->find_item(spec, plan.data_dir, study_dir).key;
  } catch (const DataError& e) {
    if (data_override) return std::nullopt;
    check.fail(where, e.what());
  }
  for (std::size_t i = 0; i < plan.items.size(); ++i)
    if (plan.items[i].key == key) return i;
  if (data_override) return std::nullopt;
  check.fail(where, "item '" + spec + "' is not one of the study's items");
}

// The grid and panel items; items of another --data folder that lack them are left out.
void choose_figure_items(Plan& plan, const fs::path& study_dir, bool data_override, const Checker& check) {
  const nlohmann::json& f = plan.study.at("figures");
  if (f.contains("grid"))
    for (std::size_t i = 0; i < f["grid"].size(); ++i)
      if (const auto k = figure_item(plan, f["grid"][i].get<std::string>(), study_dir,
                                     "/figures/grid/" + std::to_string(i), data_override, check))
        plan.grid_items.push_back(*k);
  if (plan.grid_items.empty())
    for (std::size_t i = 0; i < std::min<std::size_t>(4, plan.items.size()); ++i) plan.grid_items.push_back(i);
  if (!f.contains("panel")) return;
  if (!plan.adapter->gives_images())
    check.fail("/figures/panel",
               "the panel needs images; runs of the " + plan.adapter->pipeline() + " pipeline give none");
  plan.panel_item = figure_item(plan, f["panel"].get<std::string>(), study_dir, "/figures/panel", data_override, check);
}

// The config of one run, checked against the config schema and resolved against the plugins.
PreparedRun prepare_run(const Plan& plan, const Variant& v, std::size_t vi, const Item& item, const Base& base,
                        const Checker& check) {
  PreparedRun run;
  run.prepared = true;
  run.config.file = base.file;
  run.config.dir = base.dir;
  nlohmann::json slots = nlohmann::json::array();
  for (const auto& m : plan.metrics)
    if (m.plugin) slots.push_back({{"plugin", m.id}, {"params", m.params}});
  run.config.document = plan.adapter->apply_metrics(plan.adapter->apply_item(v.config, item, plan.data_dir), slots);
  const std::size_t index = static_cast<std::size_t>(&item - plan.items.data());
  const bool panel = plan.panel_item && *plan.panel_item == index;
  if (panel) run.config.document = plan.adapter->with_figures(std::move(run.config.document));
  const nlohmann::json& outputs = plan.study.at("outputs");
  const std::size_t every = outputs.at("sample_every").get<std::size_t>();
  const bool sampled = (every > 0 && index % every == 0) || panel ||
                       std::find(plan.grid_items.begin(), plan.grid_items.end(), index) != plan.grid_items.end();
  if (outputs.at("mode") == "light" && !sampled)
    run.config.document = plan.adapter->with_light_outputs(std::move(run.config.document));
  const std::string where = "/variants/" + std::to_string(vi) + " (" + v.name + ") on item " + item.label;
  try {
    const nlohmann::json& schema = host::schema("config");
    require_valid(schema, run.config.document, "its config");
    run.config.resolved = with_schema_defaults(schema, run.config.document);
    if (!run.config.resolved.contains("name")) run.config.resolved["name"] = plan.name;
    run.slots = resolve_slots(*plan.pipeline, run.config, *plan.registry);
  } catch (const ConfigError& e) {
    check.fail(where, e.what());
  }
  return run;
}

}  // namespace

std::size_t Plan::variant_index(const std::string& n) const {
  for (std::size_t i = 0; i < variants.size(); ++i)
    if (variants[i].name == n) return i;
  throw ConfigError("unknown variant '" + n + "'");
}

std::size_t Plan::metric_index(const std::string& id) const {
  for (std::size_t i = 0; i < metrics.size(); ++i)
    if (metrics[i].id == id) return i;
  throw ConfigError("unknown metric '" + id + "'");
}

nlohmann::json Plan::identity() const {
  nlohmann::json items_json = nlohmann::json::array(), variants_json = nlohmann::json::array(),
                 metrics_json = nlohmann::json::array();
  for (const auto& i : items) items_json.push_back(i.key);
  for (const auto& v : variants) variants_json.push_back({{"name", v.name}, {"config", v.config}});
  for (const auto& m : metrics) metrics_json.push_back({{"id", m.id}, {"params", m.params}});
  nlohmann::json id = {{"pipeline", pipeline->name()}, {"data_dir", data_dir.string()}, {"items", items_json},
                       {"variants", variants_json},    {"metrics", metrics_json},       {"seeds", seeds}};
  if (!images_dir.empty()) id["images_dir"] = images_dir.string();  // absent before image folders existed
  return id;
}

Plan make_plan(const fs::path& study_file, const std::optional<fs::path>& data_override,
               const std::vector<fs::path>& cli_plugin_dirs, const std::set<RunKey>* only) {
  Plan plan;
  plan.study_file = fs::absolute(study_file).lexically_normal();
  const Checker check{plan.study_file};
  const fs::path study_dir = plan.study_file.parent_path();
  const nlohmann::json document = read_json_file(plan.study_file.string());
  const nlohmann::json& schema = host::schema("study");
  require_valid(schema, document, plan.study_file.string() + ": study");
  plan.study = with_schema_defaults(schema, document);
  plan.name = plan.study.contains("name") ? plan.study["name"].get<std::string>() : name_from_stem(plan.study_file);

  const Base base = load_base(plan.study.at("base"), plan.study_file, check);
  plan.variants = make_variants(plan.study, base, check);
  const nlohmann::json& first = plan.variants.front().config;
  if (!first.contains("pipeline") || !first["pipeline"].is_string())
    check.fail("/base/pipeline", "the base config names no pipeline");
  const std::string pipeline = first["pipeline"].get<std::string>();
  for (std::size_t i = 0; i < plan.variants.size(); ++i)
    if (plan.variants[i].config.value("pipeline", nlohmann::json()) != pipeline)
      check.fail("/variants/" + std::to_string(i) + "/patch/pipeline",
                 "every variant must run the base's pipeline ('" + pipeline + "')");
  try {
    plan.pipeline = &find_pipeline(pipeline);
  } catch (const ConfigError& e) {
    check.fail("/base", e.what());
  }
  plan.adapter = &find_adapter(pipeline, plan.study_file.string() + ": /base/pipeline");

  std::string data_pointer = "/data";
  try {
    if (data_override) {
      data_pointer = "--data";
      plan.data_dir = fs::absolute(*data_override).lexically_normal();
    } else if (plan.study.contains("data")) {
      plan.data_dir = glyph::resolve_data_dir(plan.study["data"].get<std::string>(), study_dir);
    } else {
      data_pointer = "/base/data";
      plan.data_dir = plan.adapter->default_data_dir(first, base.dir);
    }
  } catch (const DataError& e) {
    check.fail(data_pointer, e.what());
  }
  std::error_code ec;
  if (!fs::is_directory(plan.data_dir, ec)) check.fail(data_pointer, plan.data_dir.string() + ": no such folder");
  plan.items = make_items(plan.study.at("items"), *plan.adapter, plan.data_dir, data_pointer, study_dir, check);
  if (plan.study.contains("images")) {
    plan.images_dir = (study_dir / plan.study["images"].get<std::string>()).lexically_normal();
    if (!fs::is_directory(plan.images_dir, ec)) check.fail("/images", plan.images_dir.string() + ": no such folder");
    for (auto& item : plan.items) {
      try {
        item = plan.adapter->with_image(item, plan.images_dir);
      } catch (const DataError& e) {
        check.fail("/images", e.what());
      }
    }
  }

  LoadedConfig for_paths;
  for_paths.dir = base.dir;
  for_paths.resolved = {{"plugin_paths", first.value("plugin_paths", nlohmann::json::array())}};
  const nlohmann::json& config_plugin_paths = for_paths.resolved["plugin_paths"];
  for (std::size_t k = 0; k < config_plugin_paths.size() && config_plugin_paths.is_array(); ++k) {
    if (!config_plugin_paths[k].is_string()) continue;
    const fs::path folder = (base.dir / config_plugin_paths[k].get<std::string>()).lexically_normal();
    if (!fs::is_directory(folder, ec))
      check.fail(
          "/base/plugin_paths/" + std::to_string(k),
          folder.string() + ": the folder does not exist (plugin_paths lists folders of inklearn_plugin_*.so files)");
  }
  plan.registry = make_registry(plugin_dirs(for_paths, cli_plugin_dirs));
  for (const auto& s : plan.study.at("seeds")) plan.seeds.push_back(s.get<std::uint64_t>());
  plan.metrics = make_metrics(plan.study, *plan.adapter, *plan.registry, check);
  check_names(plan, check);
  choose_figure_items(plan, study_dir, data_override.has_value(), check);

  // Every run (or every run asked for) checked and resolved, the items on the machine's cores
  // (the study's first invalid run, in item order, is the one reported).
  const auto wanted = [&](std::size_t i, std::size_t v) {
    if (only == nullptr || i == 0 || (plan.panel_item && *plan.panel_item == i) ||
        std::find(plan.grid_items.begin(), plan.grid_items.end(), i) != plan.grid_items.end())
      return true;
    for (const std::uint64_t seed : plan.seeds)
      if (only->count(RunKey{plan.items[i].key, plan.variants[v].name, seed}) != 0) return true;
    return false;
  };
  plan.runs.resize(plan.items.size());
  for_each_index(plan.items.size(), [&](std::size_t i) {
    for (std::size_t v = 0; v < plan.variants.size(); ++v)
      plan.runs[i].push_back(wanted(i, v) ? prepare_run(plan, plan.variants[v], v, plan.items[i], base, check)
                                          : PreparedRun{});
  });
  return plan;
}

}  // namespace inklearn::host::study
