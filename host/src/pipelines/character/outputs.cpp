// The results of a character run (docs/formats.md, "character results"): images, metrics.json,
// summary.json and per stroke its samples, learnt trajectory with covariances, DMP reproduction,
// generalised trajectory, mixture and a stroke.json.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/csv.hpp"
#include "inklearn/host/fit.hpp"
#include "io/json_point.hpp"
#include "pipelines/character/character.hpp"

namespace inklearn::host::character {
namespace {

const std::vector<std::string> kCovHeader = {"t", "u", "v", "cov_uu", "cov_uv", "cov_vv"};

// Every number written must be finite: a NaN or inf is a bug upstream, and the run fails.
void require_finite(const Eigen::MatrixXd& m, const std::string& what) {
  if (!m.allFinite()) throw AlgorithmError(what + " holds a non-finite value; no results are written");
}

Eigen::MatrixXd with_covariance(const Trajectory& t) {
  Eigen::MatrixXd m(t.steps(), 6);
  for (Eigen::Index i = 0; i < t.steps(); ++i) {
    const Eigen::MatrixXd& c = t.covariance[static_cast<std::size_t>(i)];
    m.row(i) << t.time[i], t.position(i, 0), t.position(i, 1), c(0, 0), 0.5 * (c(0, 1) + c(1, 0)), c(1, 1);
  }
  return m;
}

Eigen::MatrixXd positions(const Trajectory& t) {
  Eigen::MatrixXd m(t.steps(), 3);
  m << t.time, t.position;
  return m;
}

Eigen::MatrixXd samples_table(const StrokeResult& s) {
  const Eigen::Index n = s.stroke.samples.rows();
  Eigen::MatrixXd m(n, 6);
  m << s.stroke.samples, s.time.time, s.fit.axes.component.cast<double>(), s.fit.axes.l1, s.fit.axes.l2;
  return m;
}

nlohmann::json rows(const Eigen::MatrixXd& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    out.push_back(row);
  }
  return out;
}

int curved_count(const Mixture& m) {
  return static_cast<int>(std::count_if(m.components().begin(), m.components().end(),
                                        [](const Component& c) { return c.type == AxisType::kCurved; }));
}

nlohmann::json stroke_document(const StrokeResult& s) {
  const ComponentTimeline& tl = s.time.timeline;
  const TimeEncodingDiagnostics& d = s.time.diagnostics;
  nlohmann::json deviation = nullptr;
  if (s.deviation) {
    const Eigen::VectorXd& hw = s.deviation->half_width;
    std::vector<double> sorted(hw.data(), hw.data() + hw.size());
    std::sort(sorted.begin(), sorted.end());
    deviation = {
        {"filled_steps", s.deviation->filled_steps},
        {"half_width", {{"min", sorted.front()}, {"median", sorted[sorted.size() / 2]}, {"max", sorted.back()}}}};
  }
  const double length = std::max(s.length, 1e-12);
  return {{"format", "inklearn.character-stroke"},
          {"format_version", 1},
          {"stroke", s.index + 1},
          {"samples", s.stroke.samples.rows()},
          {"median", rows(s.stroke.median)},
          {"length", s.length},
          {"components", s.fit.mixture.size()},
          {"curved_components", curved_count(s.fit.mixture)},
          {"component_trials", s.component_trials},
          {"time_encoding",
           {{"duration", d.duration},
            {"median_length", d.median_length},
            {"border_jump", d.border_jump},
            {"samples_per_component", d.samples_per_component},
            {"empty_components", d.empty_components},
            {"timeline",
             {{"order", tl.order},
              {"start", tl.start},
              {"span", tl.span},
              {"l1_origin", tl.l1_origin},
              {"direction", tl.direction},
              {"time_mean", tl.time_mean},
              {"time_var", tl.time_var}}}}},
          {"regression", {{"steps", s.regression.steps()}, {"joint_components", s.joint.size()}}},
          {"deviation", deviation},
          {"dmp",
           {{"max_error", s.dmp_max_error},
            {"relative_error", s.dmp_max_error / length},
            {"end_error", s.dmp_end_error},
            {"parameters", s.dmp_parameters}}},
          {"generalised",
           {{"start", json_point(s.new_start)},
            {"end", json_point(s.new_end)},
            {"start_error", s.generalised_start_error},
            {"end_error", s.generalised_end_error},
            {"duration", s.generalised.time[s.generalised.steps() - 1] - s.generalised.time[0]}}}};
}

void write_stroke(const StrokeResult& s, const Plugins& plugins, std::uint64_t seed, ResultsDir& out) {
  const std::string dir = "strokes/" + stroke_folder(s.index) + "/";
  const std::string name = "stroke " + std::to_string(s.index + 1);
  const Eigen::MatrixXd samples = samples_table(s), learnt = with_covariance(s.learnt),
                        reproduction = positions(s.reproduction), generalised = with_covariance(s.generalised);
  require_finite(samples, name + " samples");
  require_finite(learnt, name + " learnt trajectory");
  require_finite(reproduction, name + " DMP reproduction");
  require_finite(generalised, name + " generalised trajectory");
  write_csv(out.file(dir + "samples.csv"), {"u", "v", "t", "component", "l1", "l2"}, samples);
  write_csv(out.file(dir + "learnt.csv"), kCovHeader, learnt);
  if (s.deviation) {
    const Eigen::MatrixXd regression = with_covariance(s.regression);
    require_finite(regression, name + " regression");
    write_csv(out.file(dir + "regression.csv"), kCovHeader, regression);
  }
  write_csv(out.file(dir + "reproduction.csv"), {"t", "u", "v"}, reproduction);
  write_csv(out.file(dir + "generalised.csv"), kCovHeader, generalised);
  auto mixture = plugins.registry->create_as<MixtureModel>(plugins.mixture.id, s.fit_params, "/mixture/params");
  out.write_json(dir + "mixture.json", fit_result_document(s.fit, *mixture, s.fit_params, seed, s.stroke.samples,
                                                           name + " ink samples (u, v)"));
  out.write_json(dir + "stroke.json", stroke_document(s));
}

// The stroke-level headline metrics (docs/formats.md, summary.json), null with a reason in
// `unavailable` when the run cannot give them.
void stroke_headline(const nlohmann::json& m, nlohmann::json& headline, nlohmann::json& unavailable) {
  const nlohmann::json& gt = m.at("ground_truth");
  const nlohmann::json none;
  const nlohmann::json count = m.at("count_right");
  const std::pair<const char*, nlohmann::json> values[] = {
      {"stroke_count_right", count.is_boolean() ? nlohmann::json(count.get<bool>() ? 1 : 0) : none},
      {"stroke_order_right", m.at("order_right")},
      {"stroke_direction_right", m.at("direction_right")},
      {"median_dtw_px", m.at("median_dtw_px")},
      {"turning_ratio", m.at("turning").at("learnt_ratio")},
      {"dmp_turning_ratio", m.at("turning").at("dmp_ratio")},
      {"ink_on_right_stroke", gt.is_object() ? gt.value("on_right_stroke", none) : none},
      {"true_median_dtw_px", gt.is_object() ? gt.value("true_median_dtw_px", none) : none}};
  for (const auto& [id, v] : values) {
    headline[id] = v;
    if (!v.is_null()) continue;
    const std::string key = id;
    if (key == "ink_on_right_stroke" || key == "true_median_dtw_px")
      unavailable[id] = gt.is_object()
                            ? "the ground truth gives no " +
                                  std::string(key == "ink_on_right_stroke" ? "stroke labels" : "true medians")
                            : "no ground truth (data.ground_truth)";
    else if (key == "turning_ratio" || key == "dmp_turning_ratio" || key == "median_dtw_px")
      unavailable[id] = "the medians do not turn (straight medians)";
    else
      unavailable[id] = "no prior (stroke data) to compare the strokes with";
  }
}

}  // namespace

std::string stroke_folder(int index) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%02d", index + 1);
  return buf;
}

void write_outputs(const CharacterResult& r, const Options& o, const nlohmann::json& metrics, const Plugins& plugins,
                   ResultsDir& out) {
  if (o.images) {
    write_image(r.demonstration, out.file("demonstration.png"));
    write_image(r.simulated, out.file("simulated.png"));
    write_image(r.generalised, out.file("generalised.png"));
    write_image(r.generalised_reference, out.file("generalised_reference.png"));
  }
  out.write_json("metrics.json", metrics);
  if (o.stroke_files)
    for (const auto& s : r.strokes) write_stroke(s, plugins, o.seed, out);
}

void write_summary(const CharacterResult& r, const Options& o, const Plugins& plugins, const nlohmann::json& metrics,
                   const LoadedConfig& config, ResultsDir& out) {
  nlohmann::json headline = nlohmann::json::object(), unavailable = nlohmann::json::object();
  for (const auto& [id, m] : metrics.at("image").items()) {
    headline[id] = m.at("value");
    if (!m.at("available").get<bool>()) unavailable[id] = m.at("reason");
  }
  headline["ink_iou"] = r.ink_iou;
  headline["generalised_ink_iou"] = r.generalised_ink_iou;
  headline["dmp_max_relative_error"] = metrics.at("dmp").at("max_relative_error");
  headline["dmp_max_relative_end_error"] = metrics.at("dmp").at("max_relative_end_error");
  stroke_headline(metrics.at("strokes"), headline, unavailable);
  // With an executor, the same headline for executed.png (what a study compares, study/adapter_character.cpp).
  nlohmann::json executed = nullptr;
  if (metrics.contains("executed")) {
    executed = nlohmann::json::object();
    for (const auto& [id, m] : metrics["executed"].at("image").items()) executed[id] = m.at("value");
    executed["ink_iou"] = metrics["executed"].at("ink_iou");
    const nlohmann::json& gen = metrics["executed"].at("generalised");
    if (gen.is_object()) executed["generalised_ink_iou"] = gen.at("ink_iou");
  }
  nlohmann::json images = {{"demonstration", "demonstration.png"},
                           {"simulated", "simulated.png"},
                           {"generalised", "generalised.png"},
                           {"generalised_reference", "generalised_reference.png"}};
  if (r.executed) images["executed"] = "executed.png";
  if (r.executed_generalised) images["executed_generalised"] = "executed_generalised.png";
  nlohmann::json components = nlohmann::json::array(), skipped = nlohmann::json::array();
  int total = 0, curved = 0;
  for (const auto& s : r.strokes) {
    components.push_back(s.fit.mixture.size());
    total += s.fit.mixture.size();
    curved += curved_count(s.fit.mixture);
  }
  for (const auto& s : r.skipped)
    skipped.push_back({{"stroke", s.index + 1}, {"samples", s.samples}, {"reason", s.reason}});
  out.write_json(
      "summary.json",
      {{"format", "inklearn.character-summary"},
       {"format_version", 1},
       {"name", config.resolved.at("name")},
       {"pipeline", "character"},
       {"input",
        {{"label", o.label},
         {"image", o.image.string()},
         {"stroke_data", o.stroke_data.string()},
         {"ground_truth", {{"labels", o.ground_truth.labels.string()}, {"medians", o.ground_truth.medians.string()}}},
         {"width", r.demonstration.width},
         {"height", r.demonstration.height},
         {"notes", r.notes}}},
       {"variant",
        {{"stroke_extractor", plugins.extractor.id},
         {"mixture", plugins.mixture.id},
         {"regressor", plugins.regressor.id},
         {"joint_model", o.model == JointModel::kTimeline     ? "timeline"
                         : o.model == JointModel::kTimeSlices ? "time_slices"
                                                              : "posterior"},
         {"deviation", o.deviation},
         {"primitive", plugins.primitive.id},
         {"renderer", plugins.renderer.id},
         {"executor", plugins.executor ? nlohmann::json(plugins.executor->id) : nlohmann::json(nullptr)}}},
       {"strokes",
        {{"extracted", r.strokes.size() + r.skipped.size()}, {"learnt", r.strokes.size()}, {"skipped", skipped}}},
       {"extraction", r.extraction},
       {"components", {{"per_stroke", components}, {"total", total}, {"curved", curved}}},
       {"metrics", headline},
       {"unavailable", unavailable},
       {"executed_metrics", executed},
       {"execution", execution_summary(r, plugins)},
       {"images", images},
       {"reused_fits", r.reused_fits},
       {"stage_seconds", r.seconds.wall},
       {"stage_cpu_seconds", r.seconds.cpu},
       {"seconds", r.seconds.wall.at("total")}});
}

}  // namespace inklearn::host::character
