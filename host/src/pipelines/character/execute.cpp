// The optional executor of the character pipeline: a (simulated) robot writes the learnt and the
// generalised trajectories on paper (docs/robot.md). Writes executed.png, executed_generalised.png
// and executed/: per step the tip pose, pressure, contact and joint states; per stroke the tracking
// error, time taken, time scaling and contact; the joint-limit and velocity margins.
#include <algorithm>
#include <cmath>

#include "inklearn/core/errors.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "inklearn/host/csv.hpp"
#include "pipelines/character/character.hpp"

namespace inklearn::host::character {
namespace {

// A stroke counts as written with contact held when the brush touched the paper this share of it.
constexpr double kContactHeld = 0.99;

Execution run_executor(const Plugins& plugins, const std::vector<Trajectory>& strokes, const Options& o,
                       double brush_scale, int width, int height, const RunContext& ctx) {
  auto executor =
      plugins.registry->create_as<Executor>(plugins.executor->id, plugins.executor->params, "/executor/params");
  ExecutionRequest q;
  q.strokes = strokes;
  q.width = width;
  q.height = height;
  q.paper = o.execution.paper;
  q.brush_scale = brush_scale;
  Execution e;
  e.metres_per_px = q.paper.width / width;
  e.seconds_per_unit = e.metres_per_px / o.execution.speed;
  q.seconds_per_unit = e.seconds_per_unit;
  e.run = executor->execute(q, ctx);
  return e;
}

double brush_scale_of(const Options& o, const Plugins& plugins) {
  if (o.execution.brush_scale) return *o.execution.brush_scale;
  const nlohmann::json& p = plugins.renderer.params;
  return p.contains("scale") && p["scale"].is_number() ? p["scale"].get<double>() : 3.0;
}

// Per joint: the smallest distance to a position limit (rad) and the largest |velocity| / limit.
nlohmann::json joint_margins(const ExecutionResult& r) {
  nlohmann::json joints = nlohmann::json::array();
  for (Eigen::Index j = 0; j < r.joint_position.cols(); ++j) {
    const double lo = r.joint_position.col(j).minCoeff(), hi = r.joint_position.col(j).maxCoeff();
    const double speed = r.joint_velocity.col(j).cwiseAbs().maxCoeff();
    joints.push_back({{"joint", r.joint_names[static_cast<std::size_t>(j)]},
                      {"range", {lo, hi}},
                      {"limits", {r.joint_limits(j, 0), r.joint_limits(j, 1)}},
                      {"limit_margin", std::min(lo - r.joint_limits(j, 0), r.joint_limits(j, 1) - hi)},
                      {"max_speed", speed},
                      {"velocity_limit", r.velocity_limits[j]},
                      {"velocity_use", speed / r.velocity_limits[j]}});
  }
  return joints;
}

nlohmann::json execution_document(const Execution& e) {
  const ExecutionResult& r = e.run;
  nlohmann::json strokes = nlohmann::json::array();
  double worst_rmse = 0.0, least_contact = 1.0, slowest = 1.0;
  for (std::size_t i = 0; i < r.strokes.size(); ++i) {
    const ExecutedStroke& s = r.strokes[i];
    worst_rmse = std::max(worst_rmse, s.tracking_rmse);
    least_contact = std::min(least_contact, s.contact_fraction);
    slowest = std::max(slowest, s.time_scale);
    strokes.push_back({{"stroke", i + 1},
                       {"first_step", s.first},
                       {"last_step", s.last},
                       {"tracking_rmse_mm", 1e3 * s.tracking_rmse},
                       {"tracking_max_mm", 1e3 * s.tracking_max},
                       {"seconds", s.seconds},
                       {"time_scale", s.time_scale},
                       {"contact_fraction", s.contact_fraction},
                       {"contact_held", s.contact_fraction >= kContactHeld},
                       {"note", s.note}});
  }
  const nlohmann::json joints = joint_margins(r);
  double limit_margin = 1e300, velocity_use = 0.0;
  for (const auto& j : joints) {
    limit_margin = std::min(limit_margin, j.at("limit_margin").get<double>());
    velocity_use = std::max(velocity_use, j.at("velocity_use").get<double>());
  }
  const double simulated = static_cast<double>(r.steps()) * r.dt;
  return {{"paper_mm_per_px", 1e3 * e.metres_per_px},
          {"seconds_per_time_unit", e.seconds_per_unit},
          {"steps", r.steps()},
          {"dt", r.dt},
          {"simulated_seconds", simulated},
          {"cpu_seconds", r.cpu_seconds},
          {"cpu_per_simulated_second", r.cpu_seconds / simulated},
          {"steps_per_cpu_second", r.cpu_seconds > 0 ? static_cast<double>(r.steps()) / r.cpu_seconds : 0.0},
          {"tracking_rmse_mm", 1e3 * worst_rmse},
          {"contact_fraction", least_contact},
          {"contact_held", least_contact >= kContactHeld},
          {"max_time_scale", slowest},
          {"joint_limit_margin", limit_margin},
          {"within_joint_limits", limit_margin >= 0.0},
          {"velocity_use", velocity_use},
          {"within_velocity_limits", velocity_use <= 1.0},
          {"strokes", strokes},
          {"joints", joints},
          {"notes", r.notes}};
}

void write_steps(const ExecutionResult& r, const std::filesystem::path& file) {
  std::vector<std::string> header = {"t",  "stroke", "x", "y",        "z",        "qw",       "qx",    "qy",
                                     "qz", "u",      "v", "target_u", "target_v", "pressure", "width", "contact"};
  for (const auto& j : r.joint_names) header.push_back(j);
  for (const auto& j : r.joint_names) header.push_back(j + "_velocity");
  const Eigen::Index n = r.steps(), nj = r.joint_position.cols();
  Eigen::MatrixXd m(n, 16 + 2 * nj);
  m << r.time, r.stroke.cast<double>(), r.tip, r.tip_canvas, r.target_canvas, r.pressure, r.width,
      r.contact.cast<double>(), r.joint_position, r.joint_velocity;
  write_csv(file, header, m);
}

}  // namespace

void execute_character(CharacterResult& r, const Options& o, const Plugins& plugins, const RunContext& ctx) {
  const double k = brush_scale_of(o, plugins);
  const int w = r.demonstration.width, h = r.demonstration.height;
  std::vector<Trajectory> learnt, generalised;
  for (const auto& s : r.strokes) {
    learnt.push_back(s.learnt);
    generalised.push_back(s.generalised);
  }
  r.executed = run_executor(plugins, learnt, o, k, w, h, ctx);
  r.executed->run.notes.push_back(
      "no rendered frame of the arm: MuJoCo's renderer needs an OpenGL offscreen context (EGL or OSMesa), which this "
      "build does not use; figures/executed_path.png and figures/executed_joints.png show the motion");
  if (o.execution.generalised) r.executed_generalised = run_executor(plugins, generalised, o, k, w, h, ctx);
}

nlohmann::json evaluate_execution(const CharacterResult& r, const Plugins& plugins) {
  nlohmann::json out = {{"test", "executed.png"},
                        {"image", image_metrics(plugins, r.demonstration, r.executed->run.written)},
                        {"ink_iou", glyph::ink_iou(r.demonstration, r.executed->run.written)},
                        {"ink_iou_to_simulated", glyph::ink_iou(r.simulated, r.executed->run.written)},
                        {"generalised", nullptr}};
  if (r.executed_generalised)
    out["generalised"] = {
        {"reference", "generalised_reference.png"},
        {"test", "executed_generalised.png"},
        {"ink_iou", glyph::ink_iou(r.generalised_reference, r.executed_generalised->run.written)},
        {"ink_iou_to_generalised", glyph::ink_iou(r.generalised, r.executed_generalised->run.written)}};
  return out;
}

void write_execution(const CharacterResult& r, const Plugins& plugins, ResultsDir& out) {
  const auto write_one = [&](const Execution& e, const std::string& name) {
    write_image(e.run.written, out.file(name + ".png"));
    write_steps(e.run, out.file("executed/" + name + "_steps.csv"));
    nlohmann::json doc = execution_document(e);
    doc["format"] = "inklearn.character-execution";
    doc["format_version"] = 1;
    doc["executor"] = plugins.executor->id;
    doc["image"] = name + ".png";
    out.write_json("executed/" + name + ".json", doc);
  };
  write_one(*r.executed, "executed");
  if (r.executed_generalised) write_one(*r.executed_generalised, "executed_generalised");
  const Eigen::MatrixXd& cal = r.executed->run.calibration;
  if (cal.size() > 0) {
    Eigen::MatrixXd table = cal;
    table.col(0) *= 1e3;
    table.col(1) *= 1e3;
    write_csv(out.file("executed/press_test.csv"), {"depth_mm", "compression_mm", "force_n", "width_px"}, table);
  }
}

nlohmann::json execution_summary(const CharacterResult& r, const Plugins& plugins) {
  if (!r.executed) return nullptr;
  const nlohmann::json doc = execution_document(*r.executed);
  nlohmann::json s = {{"executor", plugins.executor->id},
                      {"image", "executed.png"},
                      {"paper_mm_per_px", doc.at("paper_mm_per_px")},
                      {"tracking_rmse_mm", doc.at("tracking_rmse_mm")},
                      {"contact_fraction", doc.at("contact_fraction")},
                      {"contact_held", doc.at("contact_held")},
                      {"within_joint_limits", doc.at("within_joint_limits")},
                      {"within_velocity_limits", doc.at("within_velocity_limits")},
                      {"max_time_scale", doc.at("max_time_scale")},
                      {"simulated_seconds", doc.at("simulated_seconds")},
                      {"cpu_seconds", doc.at("cpu_seconds")}};
  return s;
}

}  // namespace inklearn::host::character
