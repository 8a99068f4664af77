#pragma once
// A study loaded, checked and expanded into its runs (docs/studies.md): what run_study executes.
// Building a Plan does all the checking -- schema, variant bases, items, metrics, every run's
// config against the config schema and its plugins -- so a bad study fails before any work.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/core/loader.hpp"
#include "inklearn/host/config.hpp"
#include "inklearn/host/pipeline.hpp"
#include "inklearn/host/study_runs.hpp"
#include "study/adapter.hpp"

namespace inklearn::host::study {

/// A metric of the study and where its values come from.
struct MetricSpec {
  std::string id;
  std::string name;  ///< as printed ("PSNR"; reported metrics: the id)
  MetricDirection direction;
  bool plugin = false;    ///< a metric plugin evaluated on the run's images (else reported by the run)
  std::string version;    ///< the plugin's version ("" for reported metrics)
  nlohmann::json params;  ///< the plugin's resolved parameters
};

struct Variant {
  std::string name;
  std::string description;
  nlohmann::json config;  ///< base merged with the patches of its chain (before the item is set)
};

/// One run's config, checked: LoadedConfig with defaults filled and its resolved plugin slots.
/// Not prepared (empty) when make_plan was asked for other runs only.
struct PreparedRun {
  LoadedConfig config;
  std::vector<ResolvedSlot> slots;
  bool prepared = false;
};

struct Plan {
  std::filesystem::path study_file;
  nlohmann::json study;  ///< the study document with defaults filled
  std::string name;
  std::filesystem::path data_dir;
  std::filesystem::path images_dir;  ///< study "images": the items' images ("" = none)
  const Pipeline* pipeline = nullptr;
  const PipelineAdapter* adapter = nullptr;
  std::unique_ptr<PluginRegistry> registry;  ///< loaded once for the whole study
  std::vector<Item> items;
  std::vector<Variant> variants;
  std::vector<std::uint64_t> seeds;
  std::vector<MetricSpec> metrics;
  std::vector<std::vector<PreparedRun>> runs;  ///< [item][variant]
  std::vector<std::size_t> grid_items;         ///< indices into items
  std::optional<std::size_t> panel_item;

  std::size_t variant_index(const std::string& name) const;
  std::size_t metric_index(const std::string& id) const;
  /// The fingerprint a resumed study must match: items, variants' configs, metrics, seeds, data.
  nlohmann::json identity() const;
};

/// Loads and checks `study_file`. \throws ConfigError "<file>: <pointer>: <what is wrong>".
/// With `only` (a Slurm task's runs), the study is checked as a whole but the runs' configs only
/// for those runs, the first item's and the figures' items (what the task runs and what its
/// summary reads): the submission checked every run, and a task of a large study should not
/// spend longer on the whole study's configs than on its own runs.
Plan make_plan(const std::filesystem::path& study_file, const std::optional<std::filesystem::path>& data_override,
               const std::vector<std::filesystem::path>& cli_plugin_dirs, const std::set<RunKey>* only = nullptr);

}  // namespace inklearn::host::study
