// Studies on the "character" pipeline: items are characters of a hanzi folder (hanzi-writer-data
// <hex>.json + <hex>.png, named by code point; the images may come from a separate folder, the
// study's "images") or image files; a run reports its metrics in summary.json (the image
// metrics, ink IoU, DMP errors, the stroke-level measures) and writes demonstration.png and
// simulated.png, the pair the metric plugins compare; with an executor, executed.png and its
// metrics take simulated.png's place.
#include <algorithm>
#include <cctype>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/glyph/package.hpp"
#include "inklearn/host/compare.hpp"
#include "study/adapter.hpp"

namespace inklearn::host::study {
namespace {

namespace fs = std::filesystem;

const std::vector<ReportedMetric>& character_metrics() {
  static const std::vector<ReportedMetric> m = {
      {"ink_iou", MetricDirection::kHigherIsBetter, "ink IoU of the simulated writing and the demonstration"},
      {"generalised_ink_iou", MetricDirection::kHigherIsBetter, "ink IoU of the half-size generalisation"},
      {"dmp_max_relative_error", MetricDirection::kLowerIsBetter, "largest DMP reproduction error / stroke length"},
      {"dmp_max_relative_end_error", MetricDirection::kLowerIsBetter, "largest DMP end-point error / stroke length"},
      {"stroke_count_right", MetricDirection::kHigherIsBetter, "1 when the extracted stroke count is the prior's"},
      {"stroke_order_right", MetricDirection::kHigherIsBetter, "share of strokes in the reference's order"},
      {"stroke_direction_right", MetricDirection::kHigherIsBetter, "share of strokes running the reference's way"},
      {"median_dtw_px", MetricDirection::kLowerIsBetter, "median DTW of learnt trajectories to their medians, px"},
      {"turning_ratio", MetricDirection::kLowerIsBetter, "turning per length of the learnt trajectories / medians'"},
      {"dmp_turning_ratio", MetricDirection::kLowerIsBetter, "turning per length of the DMP reproductions / medians'"},
      {"ink_on_right_stroke", MetricDirection::kHigherIsBetter, "share of ink samples on the true stroke"},
      {"true_median_dtw_px", MetricDirection::kLowerIsBetter, "median DTW of learnt trajectories to true medians, px"},
  };
  return m;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_image_name(const std::string& s) {
  const std::string ext = lower(fs::path(s).extension().string());
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff";
}

// The document of a character: <hex>.json (the hex-named copies) or <char>.json (the npm package's
// naming); empty when there is neither.
fs::path document_of(const fs::path& dir, const std::string& hex) {
  for (const std::string& stem : {hex, glyph::utf8_of(std::stol(hex, nullptr, 16))})
    if (fs::is_regular_file(dir / (stem + ".json"))) return dir / (stem + ".json");
  return {};
}

Item character_item(const fs::path& dir, const std::string& hex) {
  const std::string label = glyph::utf8_of(std::stol(hex, nullptr, 16));
  for (const std::string& stem : {hex, label})
    if (fs::exists(dir / (stem + ".png"))) return {hex, label, dir / (stem + ".png")};
  return {hex, label, document_of(dir, hex)};
}

class CharacterAdapter final : public PipelineAdapter {
 public:
  std::string pipeline() const override { return "character"; }

  fs::path default_data_dir(const nlohmann::json& config, const fs::path& config_dir) const override {
    const nlohmann::json data = config.value("data", nlohmann::json::object());
    if (!data.contains("hanzi_dir"))
      throw DataError("the base config names no data.hanzi_dir; give the study a \"data\" folder or --data");
    return glyph::resolve_data_dir(data["hanzi_dir"].get<std::string>(), config_dir);
  }

  bool gives_images() const override { return true; }

  std::vector<Item> list_items(const fs::path& dir) const override {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw DataError(dir.string() + ": no such folder");
    std::vector<Item> items;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.path().extension() != ".json") continue;
      const std::string stem = e.path().stem().string();
      if (glyph::is_hex_code(stem) && stem == lower(stem)) {
        items.push_back(character_item(dir, stem));
      } else if (glyph::single_code_point(stem) >= 0x80) {  // <char>.json, not package.json
        const std::string hex = glyph::hex_of(stem);
        if (!fs::is_regular_file(dir / (hex + ".json"))) items.push_back(character_item(dir, hex));
      }
    }
    if (items.empty())
      throw DataError(dir.string() +
                      ": the data folder holds no characters (hanzi-writer-data documents named by code point, e.g. "
                      "6c34.json, or by the character, e.g. 水.json)");
    std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.key < b.key; });
    return items;
  }

  Item find_item(const std::string& spec, const fs::path& dir, const fs::path& study_dir) const override {
    if (is_image_name(spec)) {
      const fs::path file = (fs::path(spec).is_absolute() ? fs::path(spec) : study_dir / spec).lexically_normal();
      if (!fs::is_regular_file(file))
        throw DataError("unknown item '" + spec + "': " + file.string() + " is not a file");
      std::string key = "image-" + file.stem().string();
      for (char& c : key)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
      return {key, file.filename().string(), file};
    }
    const std::string hex = glyph::hex_of(spec);
    if (hex.empty())
      throw DataError("unknown item '" + spec +
                      "': name a character (\"水\"), its code point (\"6c34\", \"U+6C34\") or an image file");
    const long code = std::stol(hex, nullptr, 16);
    if (!glyph::is_scalar_value(code))
      throw DataError("unknown item '" + spec + "': U+" + hex +
                      " is not a character's code point (a UTF-16 surrogate or beyond U+10FFFF)");
    if (document_of(dir, hex).empty()) {
      const std::vector<Item> all = list_items(dir);
      std::string known;
      for (std::size_t i = 0; i < all.size() && i < 20; ++i) known += " " + all[i].label;
      if (all.size() > 20) known += " ... (" + std::to_string(all.size()) + " in all)";
      throw DataError("unknown item '" + spec + "': no " + hex + ".json or " +
                      glyph::utf8_of(std::stol(hex, nullptr, 16)) + ".json in " + dir.string() +
                      "; available:" + known);
    }
    return character_item(dir, hex);
  }

  Item with_image(Item item, const fs::path& images_dir) const override {
    if (item.key.rfind("image-", 0) == 0) return item;  // an image file item is its own image
    for (const std::string& stem : {item.key, item.label})
      if (fs::is_regular_file(images_dir / (stem + ".png"))) {
        item.image = images_dir / (stem + ".png");
        item.file = item.image;
        return item;
      }
    throw DataError(images_dir.string() + ": no image of " + item.label + " (looked for " + item.key + ".png and " +
                    item.label + ".png)");
  }

  nlohmann::json apply_item(nlohmann::json config, const Item& item, const fs::path& dir) const override {
    nlohmann::json data = nlohmann::json::object();
    if (config.contains("data"))  // how a character without an image file is drawn carries over to every item
      for (const char* key : {"render_size", "font", "font_seed"})
        if (config["data"].contains(key)) data[key] = config["data"][key];
    if (item.key.rfind("image-", 0) == 0) {
      data["image"] = item.file.string();
    } else {
      data["hanzi_dir"] = dir.string();
      data["character"] = item.key;
      if (!item.image.empty()) data["image"] = item.image.string();
    }
    config["data"] = data;
    return config;
  }

  nlohmann::json apply_metrics(nlohmann::json config, const nlohmann::json& metric_slots) const override {
    config["metrics"] = metric_slots;
    return config;
  }

  nlohmann::json with_figures(nlohmann::json config) const override {
    config["outputs"]["figures"] = true;
    return config;
  }

  nlohmann::json with_light_outputs(nlohmann::json config) const override {
    config["outputs"]["figures"] = false;
    config["outputs"]["strokes"] = false;
    config["outputs"]["images"] = false;
    return config;
  }

  // What the stroke fits depend on: the input, the extractor, the mixture and the component rule.
  std::string fit_sharing_key(const nlohmann::json& c) const override {
    const nlohmann::json none, ch = c.value("character", nlohmann::json::object());
    return nlohmann::json{{"data", c.value("data", none)},
                          {"stroke_extractor", c.value("stroke_extractor", none)},
                          {"mixture", c.value("mixture", none)},
                          {"components", ch.value("components", none)},
                          {"min_stroke_samples", ch.value("min_stroke_samples", none)}}
        .dump();
  }

  std::vector<ReportedMetric> reported_metrics() const override { return character_metrics(); }

  RunReport read_report(const fs::path& run_dir, const Item&) const override {
    RunReport r;
    const nlohmann::json summary = read_json_file((run_dir / "summary.json").string());
    for (const auto& [id, value] : summary.at("metrics").items()) r.metrics[id] = metric_value_from_json(value);
    // A variant with an executor is scored on what the robot wrote (executed.png), so a study
    // compares simulated and executed writing side by side.
    const bool executed = summary.contains("executed_metrics") && summary["executed_metrics"].is_object();
    if (executed)
      for (const auto& [id, value] : summary["executed_metrics"].items()) r.metrics[id] = metric_value_from_json(value);
    for (const auto& [id, reason] : summary.at("unavailable").items()) r.unavailable[id] = reason.get<std::string>();
    for (const auto& [stage, seconds] : summary.at("stage_seconds").items()) r.stages[stage] = seconds.get<double>();
    r.demonstration = run_dir / "demonstration.png";
    r.result = run_dir / (executed ? "executed.png" : "simulated.png");
    r.images_comparable = true;
    return r;
  }
};

}  // namespace

std::unique_ptr<PipelineAdapter> make_character_adapter() { return std::make_unique<CharacterAdapter>(); }

}  // namespace inklearn::host::study
