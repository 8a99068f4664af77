#include "inklearn/host/pipeline.hpp"

#include <chrono>
#include <ctime>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/version.hpp"

namespace inklearn::host {

std::unique_ptr<PluginRegistry> make_registry(const std::vector<std::filesystem::path>& extra_dirs) {
  auto registry = std::make_unique<PluginRegistry>();
  for (const auto& dir : extra_dirs) registry->add_directory(dir);
  for (const auto& dir : PluginRegistry::default_search_path()) registry->add_directory(dir);
  return registry;
}

std::vector<std::filesystem::path> plugin_dirs(const LoadedConfig& config,
                                               const std::vector<std::filesystem::path>& cli_dirs) {
  std::vector<std::filesystem::path> dirs;
  for (const auto& p : config.resolved.at("plugin_paths")) {
    const std::filesystem::path dir(p.get<std::string>());
    dirs.push_back((dir.is_absolute() ? dir : config.dir / dir).lexically_normal());
  }
  dirs.insert(dirs.end(), cli_dirs.begin(), cli_dirs.end());
  return dirs;
}

std::vector<ResolvedSlot> resolve_slots(const Pipeline& pipeline, LoadedConfig& config,
                                        const PluginRegistry& registry) {
  std::vector<ResolvedSlot> out;
  for (const auto& spec : pipeline.slots()) {
    const std::string where = "/" + spec.key;
    if (spec.optional && !config.resolved.contains(spec.key)) continue;
    if (!config.resolved.contains(spec.key))
      throw ConfigError(where + ": the " + pipeline.name() + " pipeline needs a '" + spec.key + "' slot (a " +
                        kind_name(spec.kind) + " plugin)");
    nlohmann::json& slot = config.resolved[spec.key];
    const std::string id = slot.at("plugin").get<std::string>();
    if (!registry.contains(id)) {
      std::string known;
      for (const auto& p : registry.plugins())
        known +=
            std::string(known.empty() ? " " : ", ") + p.descriptor->id + " (" + kind_name(p.descriptor->kind) + ")";
      // The arm simulator is built only where MuJoCo was found (plugins/mujoco-arm/CMakeLists.txt).
      const std::string hint =
          id == "mujoco-arm" ? " (mujoco-arm is built only when CMake finds MuJoCo: install libmujoco-dev)" : "";
      throw ConfigError(
          where + "/plugin: unknown plugin '" + id + "'" + hint + "; loaded plugins:" +
          (known.empty() ? " none (is the plugin folder on the search path? see `inklearn plugins`)" : known));
    }
    const PluginInfo& info = registry.get(id);
    if (info.descriptor->kind != spec.kind)
      throw ConfigError(where + "/plugin: plugin '" + id + "' is a " + kind_name(info.descriptor->kind) +
                        " plugin, but the '" + spec.key + "' slot takes a " + kind_name(spec.kind) + " plugin");
    const ParamTable table{info.descriptor->params, info.descriptor->n_params};
    const Params params = Params::resolve(table, slot.value("params", nlohmann::json::object()), where + "/params");
    slot["params"] = params.json();
    out.push_back({spec.key, spec.kind, id, params.json(), &info});
  }
  return out;
}

nlohmann::json resolved_config_document(const LoadedConfig& config, const std::vector<ResolvedSlot>& slots) {
  nlohmann::json plugins = nlohmann::json::object();
  for (const auto& s : slots)
    plugins[s.key] = {{"id", s.plugin_id},
                      {"kind", kind_name(s.kind)},
                      {"version", s.info->descriptor->version},
                      {"file", s.info->path},
                      {"build_id", s.info->descriptor->build_id}};
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"format", "inklearn.resolved-config"},
          {"format_version", 1},
          {"config_file", config.file.string()},
          {"config", config.resolved},
          {"plugins", plugins},
          {"seed", config.resolved.at("seed")},
          {"host", {{"program", "inklearn"}, {"version", version()}, {"git_revision", git_revision()}}},
          {"created_utc", stamp}};
}

}  // namespace inklearn::host
