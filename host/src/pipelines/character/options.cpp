// Options of the character pipeline from a resolved config (docs/configs.md, "character"), and
// the plugins of a run.
#include <algorithm>
#include <cctype>
#include <cstdio>

#include "inklearn/core/errors.hpp"
#include "inklearn/glyph/package.hpp"
#include "inklearn/registration/synth.hpp"
#include "pipelines/character/character.hpp"

namespace inklearn::host::character {
namespace {

namespace fs = std::filesystem;

fs::path relative_to(const fs::path& dir, const std::string& p) {
  const fs::path path(p);
  return (path.is_absolute() ? path : dir / path).lexically_normal();
}

// The character's file stems in a hanzi folder: its hex code point and the character itself.
std::pair<std::string, std::string> character_names(const std::string& spec) {
  const std::string hex = glyph::hex_of(spec);
  if (hex.empty())
    throw ConfigError(
        "/data/character: '" + spec +
        "' is neither a hexadecimal code point (4 to 6 hex digits, e.g. \"6c34\") nor a single character");
  const long code = std::stol(hex, nullptr, 16);
  if (!glyph::is_scalar_value(code))
    throw ConfigError("/data/character: '" + spec + "' is not a character's code point (U+" + hex +
                      " is a UTF-16 surrogate or beyond U+10FFFF)");
  return {hex, glyph::utf8_of(code)};
}

void require_file(const std::string& pointer, const fs::path& path) {
  if (!fs::is_regular_file(path)) throw DataError(pointer + ": " + path.string() + " does not exist or is not a file");
}

void resolve_data(const LoadedConfig& config, Options& o) {
  const nlohmann::json& data = config.resolved.at("data");
  o.render_size = data.at("render_size").get<int>();
  if (data.contains("font")) {
    const std::string font = data["font"].get<std::string>();
    o.font = font == "lxgw-wenkai" ? registration::lxgw_wenkai_font() : relative_to(config.dir, font);
    if (!fs::is_regular_file(o.font)) throw DataError("/data/font: " + o.font.string() + " is not a font file");
    o.font_seed = data.at("font_seed").get<std::uint64_t>();
  }
  if (data.contains("hanzi_dir")) {
    const fs::path dir = glyph::resolve_data_dir(data["hanzi_dir"].get<std::string>(), config.dir);
    if (!fs::is_directory(dir)) throw DataError("/data/hanzi_dir: " + dir.string() + " is not a folder");
    const auto [hex, utf8] = character_names(data.at("character").get<std::string>());
    for (const std::string& stem : {hex, utf8})
      if (o.stroke_data.empty() && fs::is_regular_file(dir / (stem + ".json"))) o.stroke_data = dir / (stem + ".json");
    if (o.stroke_data.empty())
      throw DataError("/data/character: no stroke data for '" + utf8 + "' (U+" + hex + ") in " + dir.string() +
                      " (looked for " + hex + ".json and " + utf8 + ".json)");
    if (data.contains("image")) {  // a separate image (e.g. a person's writing) instead of the render
      o.image = relative_to(config.dir, data["image"].get<std::string>());
      require_file("/data/image", o.image);
    }
    // The folder's PNG render stands in for a missing image, unless a font is asked for.
    for (const std::string& stem : {hex, utf8})
      if (o.image.empty() && o.font.empty() && fs::is_regular_file(dir / (stem + ".png"))) {
        o.image = dir / (stem + ".png");
        o.image_is_render = true;
      }
    o.label = utf8;
    return;
  }
  if (data.contains("image")) o.image = relative_to(config.dir, data["image"].get<std::string>());
  if (data.contains("stroke_data")) o.stroke_data = relative_to(config.dir, data["stroke_data"].get<std::string>());
  for (const auto& [key, path] : {std::pair{"image", o.image}, std::pair{"stroke_data", o.stroke_data}})
    if (!path.empty()) require_file(std::string("/data/") + key, path);
  o.label = (o.image.empty() ? o.stroke_data : o.image).stem().string();
}

void resolve_ground_truth(const LoadedConfig& config, Options& o) {
  const nlohmann::json& data = config.resolved.at("data");
  if (!data.contains("ground_truth")) return;
  const nlohmann::json& gt = data["ground_truth"];
  for (const auto& [key, path] :
       {std::pair{"labels", &o.ground_truth.labels}, std::pair{"medians", &o.ground_truth.medians}})
    if (gt.contains(key)) {
      *path = relative_to(config.dir, gt[key].get<std::string>());
      require_file(std::string("/data/ground_truth/") + key, *path);
    }
}

ComponentRule parse_components(const nlohmann::json& c) {
  ComponentRule r;
  const std::string rule = c.at("rule").get<std::string>();
  r.mode = rule == "plugin"     ? ComponentRule::Mode::kPlugin
           : rule == "residual" ? ComponentRule::Mode::kResidual
           : rule == "width"    ? ComponentRule::Mode::kWidth
                                : ComponentRule::Mode::kLength;
  r.length_per_component = c.at("length_per_component").get<double>();
  r.widths_per_component = c.at("widths_per_component").get<double>();
  r.residual = c.at("residual").get<double>();
  r.min = c.at("min").get<int>();
  r.max = c.at("max").get<int>();
  if (r.max < r.min)
    throw ConfigError("/character/components: max (" + std::to_string(r.max) + ") is below min (" +
                      std::to_string(r.min) + ")");
  return r;
}

}  // namespace

Options parse_options(const LoadedConfig& config, const std::string& regressor_id) {
  const nlohmann::json& c = config.resolved;
  Options o;
  o.seed = c.at("seed").get<std::uint64_t>();
  resolve_data(config, o);
  resolve_ground_truth(config, o);

  const nlohmann::json& ch = c.at("character");
  o.components = parse_components(ch.at("components"));
  o.min_stroke_samples = ch.at("min_stroke_samples").get<int>();
  try {
    o.time_encoding = TimeEncodingOptions::from_json(ch.at("time_encoding"));
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("/character/time_encoding: ") + e.what());
  }
  const nlohmann::json& da = ch.at("deviation");
  o.deviation = da.at("enabled").get<bool>();
  try {
    o.deviation_options = DeviationOptions::from_json(da.at("options"));
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("/character/deviation/options: ") + e.what());
  }

  const nlohmann::json& reg = ch.at("regression");
  if (reg.at("steps").is_number_integer()) o.steps = reg["steps"].get<int>();
  o.step = reg.at("step").get<double>();
  const std::string model = reg.at("model").get<std::string>();
  if (model == "auto")
    o.model = regressor_id == "fgmr" ? JointModel::kTimeline : JointModel::kPosterior;
  else if (model == "timeline")
    o.model = JointModel::kTimeline;
  else if (model == "time_slices")
    o.model = JointModel::kTimeSlices;
  else
    o.model = JointModel::kPosterior;
  o.em_iterations = reg.at("em_iterations").get<int>();
  o.joint_reg = reg.at("joint_reg").get<double>();

  const nlohmann::json& gen = ch.at("generalise");
  o.scale = gen.at("scale").get<double>();
  if (gen.at("centre").is_array())
    o.centre = Eigen::Vector2d(gen["centre"][0].get<double>(), gen["centre"][1].get<double>());
  o.time_scale = gen.at("time_scale").get<double>();

  const nlohmann::json& ex = ch.at("execution");
  const nlohmann::json& paper = ex.at("paper");
  o.execution.paper.width = 1e-3 * paper.at("width_mm").get<double>();
  o.execution.paper.centre =
      1e-3 * Eigen::Vector2d(paper.at("centre_mm")[0].get<double>(), paper.at("centre_mm")[1].get<double>());
  o.execution.paper.yaw = paper.at("yaw_deg").get<double>() * 3.14159265358979323846 / 180.0;
  o.execution.speed = 1e-3 * ex.at("speed_mm_s").get<double>();
  if (ex.at("brush_scale").is_number()) o.execution.brush_scale = ex["brush_scale"].get<double>();
  o.execution.generalised = ex.at("generalised").get<bool>();

  const nlohmann::json& out = c.at("outputs");
  o.figures = out.at("figures").get<bool>();
  o.stroke_files = out.at("strokes").get<bool>();
  o.images = out.at("images").get<bool>();
  o.figure_width = out.at("figure_size")[0].get<int>();
  o.figure_height = out.at("figure_size")[1].get<int>();
  return o;
}

Plugins resolve_plugins(const LoadedConfig& config, const std::vector<ResolvedSlot>& slots,
                        const PluginRegistry& registry) {
  Plugins p;
  p.registry = &registry;
  for (const auto& s : slots) {
    const SlotPlugin sp{s.plugin_id, s.params};
    if (s.key == "stroke_extractor")
      p.extractor = sp;
    else if (s.key == "mixture")
      p.mixture = sp;
    else if (s.key == "regressor")
      p.regressor = sp;
    else if (s.key == "primitive")
      p.primitive = sp;
    else if (s.key == "renderer")
      p.renderer = sp;
    else if (s.key == "executor")
      p.executor = sp;
  }
  const nlohmann::json& list = config.resolved.at("metrics");
  if (list.is_string()) {  // "all"
    for (const auto& info : registry.plugins())
      if (info.descriptor->kind == PluginKind::kMetric)
        p.metrics.push_back({info.descriptor->id, nlohmann::json::object()});
    std::sort(p.metrics.begin(), p.metrics.end(), [](const SlotPlugin& a, const SlotPlugin& b) { return a.id < b.id; });
    return p;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const nlohmann::json& m = list[i];
    const std::string where = "/metrics/" + std::to_string(i);
    SlotPlugin sp{m.is_string() ? m.get<std::string>() : m.at("plugin").get<std::string>(),
                  m.is_object() ? m.value("params", nlohmann::json::object()) : nlohmann::json::object()};
    if (!registry.contains(sp.id))
      throw ConfigError(where + ": unknown metric plugin '" + sp.id + "' (see `inklearn plugins`)");
    const PluginInfo& info = registry.get(sp.id);
    if (info.descriptor->kind != PluginKind::kMetric)
      throw ConfigError(where + ": plugin '" + sp.id + "' is a " + kind_name(info.descriptor->kind) +
                        " plugin, not a metric");
    // Creating it once checks the params (the error names the pointer).
    registry.create_as<Metric>(sp.id, sp.params, where + "/params");
    p.metrics.push_back(std::move(sp));
  }
  return p;
}

}  // namespace inklearn::host::character
