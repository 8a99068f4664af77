#pragma once
/// \file pipeline.hpp
/// Pipelines: what `inklearn run` executes for a config's "pipeline". Each pipeline declares its
/// plugin slots (config key + plugin kind) and runs on a validated, resolved config. Pipelines are
/// listed in src/pipelines/registry.cpp; adding one is a new file there plus one table row (and
/// its branch in schemas/config.schema.json) -- the CLI does not change.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/core/loader.hpp"
#include "inklearn/host/config.hpp"
#include "inklearn/host/fit_cache.hpp"
#include "inklearn/host/results_dir.hpp"

namespace inklearn::host {

/// One plugin slot of a pipeline: config key ("mixture") and the kind it takes. An optional slot
/// (e.g. the character pipeline's "executor") may be absent from the config.
struct SlotSpec {
  std::string key;
  PluginKind kind;
  bool optional = false;
};

/// A slot after resolution: the plugin picked for it and its parameters with defaults filled.
struct ResolvedSlot {
  std::string key;
  PluginKind kind;
  std::string plugin_id;
  nlohmann::json params;
  const PluginInfo* info = nullptr;
};

/// Everything a pipeline run gets.
struct RunRequest {
  const LoadedConfig& config;              ///< config.resolved has every default and slot param filled
  const std::vector<ResolvedSlot>& slots;  ///< in the pipeline's slot order
  const PluginRegistry& registry;
  ResultsDir& out;  ///< write into out.staging(); the caller commits
  ProgressSink& progress;
  FitCache* fits = nullptr;  ///< fits shared with other runs of a study, or none
};

class Pipeline {
 public:
  virtual ~Pipeline() = default;
  virtual std::string name() const = 0;
  virtual std::vector<SlotSpec> slots() const = 0;
  /// Runs the pipeline and writes its results (not config.resolved.json: the caller does).
  /// \throws inklearn::Error on bad data or a failing plugin; the results folder is then discarded.
  virtual void run(const RunRequest& request) const = 0;
};

/// The pipeline registered under `name`. \throws ConfigError "/pipeline: unknown pipeline ..."
const Pipeline& find_pipeline(const std::string& name);
/// Names of every registered pipeline, sorted.
std::vector<std::string> pipeline_names();

/// A registry with the plugins of the default search path and of `extra_dirs` (searched first).
std::unique_ptr<PluginRegistry> make_registry(const std::vector<std::filesystem::path>& extra_dirs);

/// The config's plugin_paths (relative to the config file) followed by `cli_dirs`.
std::vector<std::filesystem::path> plugin_dirs(const LoadedConfig& config,
                                               const std::vector<std::filesystem::path>& cli_dirs);

/// Checks every slot of `pipeline` in `config.resolved` (an absent optional slot is left out): the plugin id is loaded
/// (ConfigError
/// "/<slot>/plugin: unknown plugin 'x'; loaded plugins: ..."), its kind fits the slot, and its
/// params resolve against the plugin's table (pointer "/<slot>/params/..."). Writes the resolved
/// params back into config.resolved.
std::vector<ResolvedSlot> resolve_slots(const Pipeline& pipeline, LoadedConfig& config, const PluginRegistry& registry);

/// The `config.resolved.json` document: resolved config, plugins (id, kind, version, file,
/// build id) per slot, seed, host version and git revision, creation time (docs/formats.md).
nlohmann::json resolved_config_document(const LoadedConfig& config, const std::vector<ResolvedSlot>& slots);

}  // namespace inklearn::host
