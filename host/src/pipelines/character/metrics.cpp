// Comparing the renderings with the demonstration: ink IoU of the simulated writing and of the
// half-size generalisation, the metric plugins, and the DMP errors (metrics.json).
#include <cmath>

#include "inklearn/core/errors.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "io/json_point.hpp"
#include "pipelines/character/character.hpp"

namespace inklearn::host::character {
namespace {

// A metric value as JSON: a number, "+inf"/"-inf" (PSNR of identical images), or null.
nlohmann::json value_json(double v) {
  if (std::isfinite(v)) return v;
  if (std::isinf(v)) return v > 0 ? "+inf" : "-inf";
  return nullptr;
}

nlohmann::json metric_entry(const Metric& m, const MetricValue& v) {
  nlohmann::json e = {{"name", m.name()},
                      {"direction", m.direction() == MetricDirection::kHigherIsBetter ? "higher" : "lower"},
                      {"ideal", value_json(m.ideal())},
                      {"available", v.available},
                      {"value", v.available ? value_json(v.value) : nlohmann::json(nullptr)}};
  if (!v.available) e["reason"] = v.reason;
  return e;
}

}  // namespace

nlohmann::json image_metrics(const Plugins& plugins, const GrayImage& reference, const GrayImage& test) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < plugins.metrics.size(); ++i) {
    const SlotPlugin& sp = plugins.metrics[i];
    auto metric = plugins.registry->create_as<Metric>(sp.id, sp.params, "/metrics/" + std::to_string(i) + "/params");
    MetricValue v;
    try {
      v = metric->evaluate(reference, test);
    } catch (const DataError& e) {  // e.g. an image too small for the metric: unavailable, not fatal
      v = MetricValue{std::nan(""), false, e.what()};
    }
    if (v.available && std::isnan(v.value)) v = MetricValue{v.value, false, metric->label() + " returned NaN"};
    out[sp.id] = metric_entry(*metric, v);
  }
  return out;
}

namespace {

nlohmann::json dmp_errors(const CharacterResult& r) {
  nlohmann::json strokes = nlohmann::json::array();
  double worst = 0.0, worst_end = 0.0;
  for (const auto& s : r.strokes) {
    const double length = std::max(s.length, 1e-12);
    worst = std::max(worst, s.dmp_max_error / length);
    worst_end = std::max(worst_end, s.dmp_end_error / length);
    strokes.push_back({{"stroke", s.index + 1},
                       {"length", s.length},
                       {"max_error", s.dmp_max_error},
                       {"relative_error", s.dmp_max_error / length},
                       {"end_error", s.dmp_end_error},
                       {"relative_end_error", s.dmp_end_error / length},
                       {"generalised_start_error", s.generalised_start_error},
                       {"generalised_end_error", s.generalised_end_error}});
  }
  return {{"max_relative_error", worst}, {"max_relative_end_error", worst_end}, {"strokes", strokes}};
}

}  // namespace

nlohmann::json evaluate(CharacterResult& r, const Options& options, const Plugins& plugins) {
  r.generalised_reference = scale_about(r.demonstration, r.centre, options.scale);
  r.ink_iou = glyph::ink_iou(r.demonstration, r.simulated);
  r.generalised_ink_iou = glyph::ink_iou(r.generalised_reference, r.generalised);
  nlohmann::json doc = {{"format", "inklearn.character-metrics"},
                        {"format_version", 1},
                        {"reference", "demonstration.png"},
                        {"test", "simulated.png"},
                        {"image", image_metrics(plugins, r.demonstration, r.simulated)},
                        {"ink_iou", r.ink_iou},
                        {"generalised",
                         {{"scale", options.scale},
                          {"centre", json_point(r.centre)},
                          {"time_scale", options.time_scale},
                          {"reference", "generalised_reference.png"},
                          {"test", "generalised.png"},
                          {"ink_iou", r.generalised_ink_iou}}},
                        {"dmp", dmp_errors(r)},
                        {"strokes", stroke_measures(r, options)}};
  if (r.executed) doc["executed"] = evaluate_execution(r, plugins);
  return doc;
}

}  // namespace inklearn::host::character
