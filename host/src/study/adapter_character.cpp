// Studies on the "character" pipeline: items are characters of a hanzi folder (hanzi-writer-data
// <hex>.json + <hex>.png, named by code point) or image files; a run reports its metrics in
// summary.json (the image metrics, ink IoU, DMP errors) and writes demonstration.png and
// simulated.png, the pair the metric plugins compare.
#include <algorithm>
#include <cctype>
#include <cstdio>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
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
  };
  return m;
}

bool is_hex(const std::string& s) {
  return s.size() >= 4 && s.size() <= 6 &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isxdigit(c) != 0; });
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// UTF-8 of a code point.
std::string utf8(long cp) {
  if (cp < 0x80) return std::string(1, static_cast<char>(cp));
  if (cp < 0x800) return {static_cast<char>(0xC0 | (cp >> 6)), static_cast<char>(0x80 | (cp & 0x3F))};
  if (cp < 0x10000)
    return {static_cast<char>(0xE0 | (cp >> 12)), static_cast<char>(0x80 | ((cp >> 6) & 0x3F)),
            static_cast<char>(0x80 | (cp & 0x3F))};
  return {static_cast<char>(0xF0 | (cp >> 18)), static_cast<char>(0x80 | ((cp >> 12) & 0x3F)),
          static_cast<char>(0x80 | ((cp >> 6) & 0x3F)), static_cast<char>(0x80 | (cp & 0x3F))};
}

// The code point of a string holding exactly one UTF-8 character, or -1.
long single_code_point(const std::string& s) {
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  if (s.empty()) return -1;
  std::size_t len = b[0] < 0x80             ? 1
                    : (b[0] & 0xE0) == 0xC0 ? 2
                    : (b[0] & 0xF0) == 0xE0 ? 3
                    : (b[0] & 0xF8) == 0xF0 ? 4
                                            : 0;
  if (len == 0 || len != s.size()) return -1;
  long cp = len == 1 ? b[0] : b[0] & (0x7F >> len);
  for (std::size_t i = 1; i < len; ++i) {
    if ((b[i] & 0xC0) != 0x80) return -1;
    cp = (cp << 6) | (b[i] & 0x3F);
  }
  return cp;
}

// "6c34", "U+6C34" or "水" -> "6c34"; "" when the spec names no code point.
std::string hex_of(const std::string& spec) {
  std::string s = spec;
  if (s.size() > 2 && (s[0] == 'U' || s[0] == 'u') && s[1] == '+') s = s.substr(2);
  if (is_hex(s)) return lower(s);
  const long cp = single_code_point(spec);
  if (cp < 0) return "";
  char hex[16];
  std::snprintf(hex, sizeof hex, "%04lx", cp);
  return hex;
}

bool is_image_name(const std::string& s) {
  const std::string ext = lower(fs::path(s).extension().string());
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff";
}

Item character_item(const fs::path& dir, const std::string& hex) {
  const fs::path png = dir / (hex + ".png");
  return {hex, utf8(std::stol(hex, nullptr, 16)), fs::exists(png) ? png : dir / (hex + ".json")};
}

class CharacterAdapter final : public PipelineAdapter {
 public:
  std::string pipeline() const override { return "character"; }

  fs::path default_data_dir(const nlohmann::json& config, const fs::path& config_dir) const override {
    const nlohmann::json data = config.value("data", nlohmann::json::object());
    if (!data.contains("hanzi_dir"))
      throw DataError("the base config names no data.hanzi_dir; give the study a \"data\" folder or --data");
    const fs::path dir(data["hanzi_dir"].get<std::string>());
    return (dir.is_absolute() ? dir : config_dir / dir).lexically_normal();
  }

  bool gives_images() const override { return true; }

  std::vector<Item> list_items(const fs::path& dir) const override {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw DataError(dir.string() + ": no such folder");
    std::vector<Item> items;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string stem = e.path().stem().string();
      if (e.path().extension() == ".json" && is_hex(stem) && stem == lower(stem))
        items.push_back(character_item(dir, stem));
    }
    if (items.empty())
      throw DataError(dir.string() +
                      ": the data folder holds no characters (hanzi-writer-data <hex>.json files named by code point, "
                      "e.g. 6c34.json)");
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
    const std::string hex = hex_of(spec);
    if (hex.empty())
      throw DataError("unknown item '" + spec +
                      "': name a character (\"水\"), its code point (\"6c34\", \"U+6C34\") or an image file");
    if (!fs::is_regular_file(dir / (hex + ".json"))) {
      std::string known;
      for (const auto& item : list_items(dir)) known += " " + item.label;
      throw DataError("unknown item '" + spec + "': no " + hex + ".json in " + dir.string() + "; available:" + known);
    }
    return character_item(dir, hex);
  }

  nlohmann::json apply_item(nlohmann::json config, const Item& item, const fs::path& dir) const override {
    nlohmann::json data = nlohmann::json::object();
    if (config.contains("data") && config["data"].contains("render_size"))
      data["render_size"] = config["data"]["render_size"];
    if (item.key.rfind("image-", 0) == 0) {
      data["image"] = item.file.string();
    } else {
      data["hanzi_dir"] = dir.string();
      data["character"] = item.key;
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
    for (const auto& [id, reason] : summary.at("unavailable").items()) r.unavailable[id] = reason.get<std::string>();
    for (const auto& [stage, seconds] : summary.at("stage_seconds").items()) r.stages[stage] = seconds.get<double>();
    r.demonstration = run_dir / "demonstration.png";
    r.result = run_dir / "simulated.png";
    r.images_comparable = true;
    return r;
  }
};

}  // namespace

std::unique_ptr<PipelineAdapter> make_character_adapter() { return std::make_unique<CharacterAdapter>(); }

}  // namespace inklearn::host::study
