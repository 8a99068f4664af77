#include <iomanip>
#include <ostream>
#include <sstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/host/commands.hpp"
#include "inklearn/host/config.hpp"
#include "inklearn/host/csv.hpp"
#include "inklearn/host/pipeline.hpp"
#include "inklearn/host/results_dir.hpp"
#include "inklearn/host/schemas.hpp"

namespace inklearn::host {
namespace {

nlohmann::json param_json(const ParamSpec& s) {
  static const char* const kTypes[] = {"?", "integer", "number", "boolean", "string", "enum"};
  const auto t = static_cast<std::uint32_t>(s.type);
  nlohmann::json j = {{"name", s.name},
                      {"type", t < 6 ? kTypes[t] : "?"},
                      {"default", nlohmann::json::parse(s.default_json)},
                      {"doc", s.doc != nullptr ? s.doc : ""},
                      {"allow_auto", s.allow_auto}};
  if (s.type == ParamType::kInteger)
    j["range"] = {static_cast<long long>(s.min), static_cast<long long>(s.max)};
  else if (s.type == ParamType::kNumber)
    j["range"] = {s.min, s.max};
  if (s.type == ParamType::kEnum && s.choices != nullptr) j["choices"] = s.choices;
  return j;
}

std::string range_text(const nlohmann::json& p) {
  if (p.contains("choices")) return "one of " + p["choices"].get<std::string>();
  if (p.contains("range")) {
    std::ostringstream r;
    const auto bound = [](const nlohmann::json& v) {
      return v.is_number_integer() ? v.dump() : format_number(v.get<double>());
    };
    r << "[" << bound(p["range"][0]) << ", " << bound(p["range"][1]) << "]";
    return r.str() + (p["allow_auto"].get<bool>() ? " or \"auto\"" : "");
  }
  return p["allow_auto"].get<bool>() ? "or \"auto\"" : "";
}

// The config's plugin_paths must be folders: a missing one would silently load nothing from it.
void require_config_plugin_folders(const LoadedConfig& config) {
  if (!config.resolved.contains("plugin_paths")) return;
  const nlohmann::json& paths = config.resolved["plugin_paths"];
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const std::filesystem::path dir = (config.dir / paths[k].get<std::string>()).lexically_normal();
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      throw ConfigError(config.file.string() + ": /plugin_paths/" + std::to_string(k) + ": " + dir.string() +
                        (std::filesystem::exists(dir, ec) ? ": not a folder" : ": the folder does not exist") +
                        " (plugin_paths lists folders of inklearn_plugin_*.so files)");
  }
}

}  // namespace

void require_plugin_folders(const PathList& dirs, const std::string& option) {
  for (const auto& dir : dirs) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      throw ConfigError(option + " " + dir.string() +
                        (std::filesystem::exists(dir, ec) ? ": not a folder" : ": the folder does not exist") +
                        " (it names a folder of inklearn_plugin_*.so files)");
  }
}

void list_plugins(const PathList& plugin_dirs, bool json, std::ostream& out) {
  const auto registry = make_registry(plugin_dirs);
  nlohmann::json plugins = nlohmann::json::array(), rejected = nlohmann::json::array(), path = nlohmann::json::array();
  for (const auto& p : registry->plugins())
    plugins.push_back({{"id", p.descriptor->id},
                       {"kind", kind_name(p.descriptor->kind)},
                       {"version", p.descriptor->version},
                       {"summary", p.descriptor->summary},
                       {"file", p.path}});
  for (const auto& r : registry->rejected()) rejected.push_back({{"file", r.path}, {"reason", r.reason}});
  for (const auto& d : plugin_dirs) path.push_back(d.string());
  for (const auto& d : PluginRegistry::default_search_path()) path.push_back(d.string());
  if (json) {
    out << nlohmann::json{{"plugins", plugins}, {"rejected", rejected}, {"search_path", path}}.dump(2) << '\n';
    return;
  }
  if (plugins.empty()) out << "no plugins found\n";
  for (const auto& p : plugins)
    out << std::left << std::setw(12) << p["id"].get<std::string>() << " " << std::setw(19)
        << p["kind"].get<std::string>() << " " << std::setw(8) << p["version"].get<std::string>() << " "
        << p["summary"].get<std::string>() << "\n"
        << std::string(13, ' ') << p["file"].get<std::string>() << "\n";
  for (const auto& r : rejected)
    out << "rejected: " << r["file"].get<std::string>() << ": " << r["reason"].get<std::string>() << "\n";
  out << "search path:";
  for (const auto& d : path) out << " " << d.get<std::string>();
  out << "\n";
}

void describe_plugin(const std::string& id, const PathList& plugin_dirs, bool json, std::ostream& out) {
  const auto registry = make_registry(plugin_dirs);
  const PluginInfo& info = registry->get(id);
  const PluginDescriptor& d = *info.descriptor;
  nlohmann::json params = nlohmann::json::array();
  for (const auto& s : ParamTable{d.params, d.n_params}) params.push_back(param_json(s));
  if (json) {
    out << nlohmann::json{{"id", d.id},           {"kind", kind_name(d.kind)}, {"version", d.version},
                          {"summary", d.summary}, {"file", info.path},         {"build_id", d.build_id},
                          {"params", params}}
               .dump(2)
        << '\n';
    return;
  }
  out << d.id << " " << d.version << " (" << kind_name(d.kind) << ")\n  " << d.summary << "\n  file: " << info.path
      << "\nparameters:\n";
  if (params.empty()) out << "  (none)\n";
  for (const auto& p : params) {
    out << "  " << p["name"].get<std::string>() << " (" << p["type"].get<std::string>() << ", default "
        << p["default"].dump();
    const std::string range = range_text(p);
    out << (range.empty() ? "" : ", " + range) << ")\n      " << p["doc"].get<std::string>() << "\n";
  }
}

void print_schema(const std::string& name, const PathList& plugin_dirs, std::ostream& out) {
  if (has_schema(name)) {
    out << schema(name).dump(2) << '\n';
    return;
  }
  const auto registry = make_registry(plugin_dirs);
  if (!registry->contains(name)) {
    std::string docs;
    for (const auto& n : schema_names()) docs += " " + n;
    throw ConfigError("schema: '" + name + "' is neither a document schema (" + docs.substr(1) +
                      ") nor a loaded plugin; see `inklearn plugins`");
  }
  const PluginDescriptor& d = *registry->get(name).descriptor;
  nlohmann::json s = params_schema(ParamTable{d.params, d.n_params});
  s["title"] = std::string("parameters of ") + d.id + " " + d.version;
  out << s.dump(2) << '\n';
}

void validate_file(const std::filesystem::path& file, const std::string& schema_name, const PathList& plugin_dirs,
                   std::ostream& out) {
  if (schema_name != "config") {
    require_valid(schema(schema_name), read_json_file(file.string()), file.string() + ": " + schema_name + " document");
    out << file.string() << ": valid " << schema_name << " document\n";
    return;
  }
  LoadedConfig config = load_config(file);
  const Pipeline& pipeline = find_pipeline(config.resolved.at("pipeline").get<std::string>());
  require_config_plugin_folders(config);
  const auto registry = make_registry(host::plugin_dirs(config, plugin_dirs));
  const auto slots = resolve_slots(pipeline, config, *registry);
  out << file.string() << ": valid " << pipeline.name() << " config";
  for (const auto& s : slots) out << "; " << s.key << " " << s.plugin_id << "@" << s.info->descriptor->version;
  out << "\n";
}

void run_config(const std::filesystem::path& config_file, const std::filesystem::path& out_dir, bool force,
                const PathList& plugin_dirs, ProgressSink& progress, std::ostream& out) {
  LoadedConfig config = load_config(config_file);
  refuse_output_over_inputs(out_dir, config_inputs(config));
  const Pipeline& pipeline = find_pipeline(config.resolved.at("pipeline").get<std::string>());
  require_config_plugin_folders(config);
  const auto registry = make_registry(host::plugin_dirs(config, plugin_dirs));
  const auto slots = resolve_slots(pipeline, config, *registry);
  ResultsDir results(out_dir, force);
  results.write_json("config.resolved.json", resolved_config_document(config, slots));
  pipeline.run(RunRequest{config, slots, *registry, results, progress});
  results.commit();
  out << "results: " << results.final_path().string() << "\n";
}

void fit_points(const FitOptions& options, const PathList& plugin_dirs, ProgressSink& progress, std::ostream& out) {
  const auto registry = make_registry(plugin_dirs);
  const FitRun run = run_fit(options, *registry, progress);
  const nlohmann::json& doc = run.document;
  const std::filesystem::path dir = std::filesystem::absolute(options.out).lexically_normal();
  out << "mixture: " << (dir / "mixture.json").string() << " (" << doc["mixture"]["components"].size()
      << " components, " << doc["iterations"] << " iterations, log-likelihood " << doc["log_likelihood"] << ")\n";
  for (const auto& f : run.figures) out << "figure: " << (dir / f).string() << "\n";
  for (const auto& n : run.notes) out << "note: " << n << "\n";
}

}  // namespace inklearn::host
