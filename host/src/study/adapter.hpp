#pragma once
// What the study runner needs to know about a pipeline (docs/studies.md, "Pipelines"): how items
// are found in a data folder and put into a config, which metrics a run reports (with their
// direction), and where a run's images are. One adapter per pipeline, listed in
// adapter.cpp; the runner itself is generic.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/metric.hpp"

namespace inklearn::host::study {

/// One thing a variant runs on.
struct Item {
  std::string key;                ///< file-safe and unique ("6c34", "CShape"): run folders, runs.jsonl
  std::string label;              ///< as a person names it ("水", "CShape")
  std::filesystem::path file;     ///< the item's main input file (an image, a .mat file)
  std::filesystem::path image{};  ///< from the study's image folder ("images"): the image to learn from; "" = none
};

/// A metric a pipeline's run reports by itself (not a metric plugin).
struct ReportedMetric {
  std::string id;
  MetricDirection direction;
  std::string doc;
};

/// What one finished run produced, read back from its results folder.
struct RunReport {
  std::map<std::string, double> metrics;           ///< reported metric id -> value (NaN: not computed)
  std::map<std::string, std::string> unavailable;  ///< metric id -> reason, for metrics the run could not compute
  std::map<std::string, double> stages;            ///< stage -> seconds
  std::filesystem::path demonstration;             ///< the image the result is compared with ("" = none)
  std::filesystem::path result;                    ///< the run's rendering, or its figure ("" = none)
  bool images_comparable = false;                  ///< demonstration and result are the pair the metric plugins compare
};

class PipelineAdapter {
 public:
  virtual ~PipelineAdapter() = default;
  virtual std::string pipeline() const = 0;
  /// The data folder of a config (a document, relative paths against `config_dir`) when neither
  /// the study nor --data names one.
  virtual std::filesystem::path default_data_dir(const nlohmann::json& config,
                                                 const std::filesystem::path& config_dir) const = 0;
  /// True when runs give a demonstration image and a rendering (metric plugins apply).
  virtual bool gives_images() const = 0;
  /// Every item of `data_dir`, sorted. \throws DataError when the folder is missing or holds none.
  virtual std::vector<Item> list_items(const std::filesystem::path& data_dir) const = 0;
  /// The item a study names `spec` (relative paths against `study_dir`).
  /// \throws DataError "unknown item ..." listing what is available.
  virtual Item find_item(const std::string& spec, const std::filesystem::path& data_dir,
                         const std::filesystem::path& study_dir) const = 0;
  /// `item` with its image from the study's image folder (study "images", docs/studies.md).
  /// \throws DataError when the folder has no image for it; the default: the pipeline takes none.
  virtual Item with_image(Item item, const std::filesystem::path& images_dir) const {
    (void)images_dir;
    throw DataError("the " + pipeline() + " pipeline takes no image folder (item " + item.label + ")");
  }
  /// `config` (a pipeline config document) set up to run on `item` only.
  virtual nlohmann::json apply_item(nlohmann::json config, const Item& item,
                                    const std::filesystem::path& data_dir) const = 0;
  /// `config` set to compute these metric plugins itself (`metric_slots`: [{plugin, params}]);
  /// unchanged when the pipeline computes no image metrics.
  virtual nlohmann::json apply_metrics(nlohmann::json config, const nlohmann::json& metric_slots) const {
    (void)metric_slots;
    return config;
  }
  /// `config` set to write the pipeline's own figures (for the study's panel item).
  virtual nlohmann::json with_figures(nlohmann::json config) const { return config; }
  /// The config of a run in a light study (outputs.mode "light"): only what the summary and a
  /// later look at the run need (its config, summary.json and metrics).
  virtual nlohmann::json with_light_outputs(nlohmann::json config) const { return config; }
  /// Runs of one item and seed whose resolved configs give the same non-empty key here fit the
  /// same mixtures: the runner runs them one after another on one FitCache (docs/studies.md,
  /// "Shared fits"). The key only groups runs; the cache itself compares every fit's inputs.
  virtual std::string fit_sharing_key(const nlohmann::json& resolved_config) const {
    (void)resolved_config;
    return {};
  }
  /// The metrics a run reports by itself.
  virtual std::vector<ReportedMetric> reported_metrics() const = 0;
  /// Reads what a run wrote into `run_dir`.
  virtual RunReport read_report(const std::filesystem::path& run_dir, const Item& item) const = 0;
};

/// The adapter of `pipeline`. \throws ConfigError naming the pipelines that studies support.
const PipelineAdapter& find_adapter(const std::string& pipeline, const std::string& where);

std::unique_ptr<PipelineAdapter> make_lasa_adapter();
std::unique_ptr<PipelineAdapter> make_character_adapter();

}  // namespace inklearn::host::study
