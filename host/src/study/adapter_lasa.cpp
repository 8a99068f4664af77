// Studies on the "lasa" pipeline: items are LASA shapes (.mat files); a run reports the headline
// metrics of its summary.json (docs/formats.md) and its figure.png is the grid picture.
#include <algorithm>
#include <cmath>
#include <limits>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/host/lasa_data.hpp"
#include "study/adapter.hpp"

namespace inklearn::host::study {
namespace {

namespace fs = std::filesystem;

const std::vector<ReportedMetric>& lasa_metrics() {
  static const std::vector<ReportedMetric> m = {
      {"gmr_rmse_to_demo_mean", MetricDirection::kLowerIsBetter, "RMSE of the GMR mean to the demo mean"},
      {"gmr_dtw_mean_to_demo_mean", MetricDirection::kLowerIsBetter, "DTW mean cost of the GMR mean to the demo mean"},
      {"gmr_rmse_to_demos_average", MetricDirection::kLowerIsBetter, "RMSE of the GMR mean to each demo, averaged"},
      {"tube_3sigma_fraction", MetricDirection::kHigherIsBetter, "share of demo points inside the GMR 3-sigma tube"},
      {"dmp_rmse_to_demo_mean", MetricDirection::kLowerIsBetter, "RMSE of the DMP reproduction to the demo mean"},
      {"dmp_rmse_to_gmr", MetricDirection::kLowerIsBetter, "RMSE of the DMP reproduction to the GMR mean"},
      {"dmp_generalised_goal_error", MetricDirection::kLowerIsBetter, "goal error of the generalised DMP rollout"},
  };
  return m;
}

class LasaAdapter final : public PipelineAdapter {
 public:
  std::string pipeline() const override { return "lasa"; }

  fs::path default_data_dir(const nlohmann::json& config, const fs::path& config_dir) const override {
    const nlohmann::json data = config.value("data", nlohmann::json::object());
    return resolve_lasa_dir(
        data.contains("lasa_dir") ? std::optional<std::string>(data["lasa_dir"].get<std::string>()) : std::nullopt,
        config_dir);
  }

  bool gives_images() const override { return false; }

  std::vector<Item> list_items(const fs::path& data_dir) const override {
    std::vector<Item> items;
    for (const auto& name : list_lasa_shapes(data_dir)) items.push_back({name, name, data_dir / (name + ".mat")});
    if (items.empty()) throw DataError(data_dir.string() + ": the data folder holds no LASA .mat files");
    return items;
  }

  Item find_item(const std::string& spec, const fs::path& data_dir, const fs::path&) const override {
    const std::vector<Item> all = list_items(data_dir);
    for (const auto& item : all)
      if (item.key == spec) return item;
    std::string known;
    for (const auto& item : all) known += " " + item.key;
    throw DataError("unknown item '" + spec + "' (no " + spec + ".mat in " + data_dir.string() +
                    "); available:" + known);
  }

  nlohmann::json apply_item(nlohmann::json config, const Item& item, const fs::path& data_dir) const override {
    config["data"]["lasa_dir"] = data_dir.string();
    config["data"]["shapes"] = nlohmann::json::array({item.key});
    return config;
  }

  std::vector<ReportedMetric> reported_metrics() const override { return lasa_metrics(); }

  RunReport read_report(const fs::path& run_dir, const Item& item) const override {
    RunReport r;
    const nlohmann::json summary = read_json_file((run_dir / "summary.json").string());
    const nlohmann::json& row = summary.at("shapes").at(0);
    for (const auto& m : lasa_metrics())
      r.metrics[m.id] = row.contains(m.id) && row[m.id].is_number() ? row[m.id].get<double>()
                                                                    : std::numeric_limits<double>::quiet_NaN();
    const nlohmann::json metrics = read_json_file((run_dir / item.key / "metrics.json").string());
    r.stages["mixture"] = metrics.at("mixture").at("seconds").get<double>();
    r.stages["pipeline"] = summary.at("seconds").get<double>();
    const fs::path figure = run_dir / item.key / "figure.png";
    if (fs::exists(figure)) r.result = figure;
    return r;
  }
};

}  // namespace

std::unique_ptr<PipelineAdapter> make_lasa_adapter() { return std::make_unique<LasaAdapter>(); }

}  // namespace inklearn::host::study
