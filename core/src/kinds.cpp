// Non-virtual entry points of the plugin kinds: input checks, the exception firewall and result
// checks live here, in core, so every plugin gets them and none can skip them.
#include <chrono>
#include <cmath>
#include <set>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/executor.hpp"
#include "inklearn/core/kinds/metric.hpp"
#include "inklearn/core/kinds/mixture_model.hpp"
#include "inklearn/core/kinds/movement_primitive.hpp"
#include "inklearn/core/kinds/regressor.hpp"
#include "inklearn/core/kinds/renderer.hpp"
#include "inklearn/core/kinds/stroke_extractor.hpp"

namespace inklearn {
namespace {

// The message is `what` followed by `detail`, built only for an error: the checks run per step of
// every trajectory.
void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& m, const std::string& what, const char* detail = "") {
  if (!m.allFinite()) {
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      for (Eigen::Index c = 0; c < m.cols(); ++c)
        if (!std::isfinite(m(r, c)))
          throw DataError(what + detail + " has a non-finite value (NaN or inf) at row " + std::to_string(r) +
                          ", column " + std::to_string(c));
  }
}

}  // namespace

MixtureModel::~MixtureModel() = default;
Regressor::~Regressor() = default;
MovementPrimitive::~MovementPrimitive() = default;
StrokeExtractor::~StrokeExtractor() = default;
Renderer::~Renderer() = default;
Metric::~Metric() = default;
Executor::~Executor() = default;

FitResult MixtureModel::fit(const Eigen::Ref<const Eigen::MatrixXd>& samples, const RunContext& ctx) {
  if (samples.rows() == 0 || samples.cols() == 0)
    throw DataError("mixture fit: the sample set is empty (" + std::to_string(samples.rows()) + " x " +
                    std::to_string(samples.cols()) + ")");
  require_finite(samples, "mixture fit: the sample set");
  const auto t0 = std::chrono::steady_clock::now();
  FitResult result = plugin_firewall(*this, "fit", [&] { return do_fit(samples, ctx); });
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (result.mixture.dim() != samples.cols())
    throw AlgorithmError("plugin '" + label() + "' fit: returned a mixture of dimension " +
                         std::to_string(result.mixture.dim()) + " for " + std::to_string(samples.cols()) +
                         "-D samples");
  try {
    result.mixture.validate();
  } catch (const AlgorithmError& e) {
    throw AlgorithmError("plugin '" + label() + "' fit: invalid result: " + e.what());
  }
  if (result.axes.component.size() != samples.rows()) result.axes = result.mixture.axis_coordinates(samples);
  return result;
}

RegressionResult Regressor::predict(const RegressionQuery& q) const {
  if (q.model == nullptr) throw ConfigError("regression: no model given");
  const int d = q.model->dim();
  if (q.input_dims.empty() || q.output_dims.empty())
    throw ConfigError("regression: input_dims and output_dims must both be non-empty");
  std::set<int> seen;
  for (int i : q.input_dims) {
    if (i < 0 || i >= d)
      throw ConfigError("regression: input dimension " + std::to_string(i) + " is outside the model's 0.." +
                        std::to_string(d - 1));
    if (!seen.insert(i).second) throw ConfigError("regression: dimension " + std::to_string(i) + " given twice");
  }
  for (int o : q.output_dims) {
    if (o < 0 || o >= d)
      throw ConfigError("regression: output dimension " + std::to_string(o) + " is outside the model's 0.." +
                        std::to_string(d - 1));
    if (!seen.insert(o).second)
      throw ConfigError("regression: dimension " + std::to_string(o) + " is both input and output or repeated");
  }
  if (q.inputs.cols() != static_cast<Eigen::Index>(q.input_dims.size()))
    throw DataError("regression: queries have " + std::to_string(q.inputs.cols()) + " columns, expected " +
                    std::to_string(q.input_dims.size()));
  require_finite(q.inputs, "regression: the query inputs");
  RegressionResult r = plugin_firewall(*this, "predict", [&] { return do_predict(q); });
  if (r.mean.rows() != q.inputs.rows() || r.mean.cols() != static_cast<Eigen::Index>(q.output_dims.size()) ||
      r.covariance.size() != static_cast<std::size_t>(q.inputs.rows()))
    throw AlgorithmError("plugin '" + label() + "' predict: result has the wrong shape");
  if (!r.mean.allFinite()) throw AlgorithmError("plugin '" + label() + "' predict: non-finite mean");
  for (const auto& c : r.covariance)
    if (!c.allFinite()) throw AlgorithmError("plugin '" + label() + "' predict: non-finite covariance");
  return r;
}

void MovementPrimitive::learn(const Trajectory& demo, const RunContext& ctx) {
  if (demo.steps() < 3)
    throw DataError("movement primitive: the demonstration has " + std::to_string(demo.steps()) +
                    " steps; at least 3 are needed");
  if (demo.time.size() != demo.steps())
    throw DataError("movement primitive: " + std::to_string(demo.time.size()) + " time stamps for " +
                    std::to_string(demo.steps()) + " positions");
  if (demo.dim() < 1)
    throw DataError("movement primitive: the demonstration's positions have 0 columns; at least 1 dimension is needed");
  require_finite(demo.position, "movement primitive: the demonstration");
  require_finite(demo.time, "movement primitive: the demonstration's time");
  for (Eigen::Index i = 1; i < demo.time.size(); ++i)
    if (!(demo.time[i] > demo.time[i - 1]))
      throw DataError("movement primitive: time is not strictly increasing at step " + std::to_string(i));
  learnt_ = false;
  plugin_firewall(*this, "learn", [&] { do_learn(demo, ctx); });
  learnt_ = true;
}

Trajectory MovementPrimitive::rollout(const RolloutSpec& spec) const {
  if (!learnt_) throw AlgorithmError("plugin '" + label() + "' rollout: called before learn()");
  if (!(spec.time_scale > 0) || !std::isfinite(spec.time_scale))
    throw ConfigError("rollout: time_scale must be a finite number > 0");
  require_finite(spec.start, "rollout: the start point");
  require_finite(spec.goal, "rollout: the goal point");
  Trajectory t = plugin_firewall(*this, "rollout", [&] { return do_rollout(spec); });
  require_finite(t.position, "plugin '" + label() + "' rollout: the result");
  return t;
}

nlohmann::json MovementPrimitive::parameters() const {
  if (!learnt_) throw AlgorithmError("plugin '" + label() + "' parameters: called before learn()");
  return plugin_firewall(*this, "parameters", [&] { return do_parameters(); });
}

StrokeSet StrokeExtractor::extract(const StrokeInput& input, const RunContext& ctx) {
  const auto& im = input.image;
  if (im.width <= 0 || im.height <= 0)
    throw DataError(input.source + ": the image is empty (" + std::to_string(im.width) + "x" +
                    std::to_string(im.height) + ")");
  if (im.pixels.size() != static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height))
    throw DataError(input.source + ": pixel buffer does not match the image size");
  StrokeSet s = plugin_firewall(*this, "extract", [&] { return do_extract(input, ctx); });
  if (s.strokes.empty()) throw DataError(input.source + ": no strokes were found (no ink?)");
  for (std::size_t i = 0; i < s.strokes.size(); ++i) {
    const auto& st = s.strokes[i];
    const std::string name = input.source + ": stroke " + std::to_string(i + 1);
    if (st.samples.rows() == 0 || st.samples.cols() != 2) throw DataError(name + " has no ink samples");
    if (st.median.rows() < 2 || st.median.cols() != 2) throw DataError(name + " has no direction (median < 2 points)");
    require_finite(st.samples, name, " samples");
    require_finite(st.median, name, " median");
  }
  return s;
}

GrayImage Renderer::render(const RenderRequest& request) const {
  if (request.width <= 0 || request.height <= 0)
    throw ConfigError("render: canvas size " + std::to_string(request.width) + "x" + std::to_string(request.height) +
                      " must be positive");
  for (std::size_t i = 0; i < request.strokes.size(); ++i) {
    const Trajectory& t = request.strokes[i];
    const std::string name = "render: stroke " + std::to_string(i + 1);
    if (t.position.cols() != 2) throw DataError(name + " positions must have 2 columns (u, v)");
    if (t.covariance.size() != static_cast<std::size_t>(t.steps()))
      throw DataError(name + " has " + std::to_string(t.covariance.size()) + " covariances for " +
                      std::to_string(t.steps()) + " steps");
    require_finite(t.position, name, " positions");
    for (const auto& c : t.covariance) {
      if (c.rows() != 2 || c.cols() != 2) throw DataError(name + " covariances must be 2 x 2");
      require_finite(c, name, " covariance");
    }
  }
  GrayImage out = plugin_firewall(*this, "render", [&] { return do_render(request); });
  if (out.width != request.width || out.height != request.height ||
      out.pixels.size() != static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height))
    throw AlgorithmError("plugin '" + label() + "' render: result has the wrong size");
  return out;
}

MetricValue Metric::evaluate(const GrayImage& reference, const GrayImage& test) const {
  auto check = [](const GrayImage& im, const char* which) {
    if (im.width <= 0 || im.height <= 0 ||
        im.pixels.size() != static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height))
      throw DataError(std::string("metric: the ") + which + " image is empty or malformed");
  };
  check(reference, "reference");
  check(test, "test");
  if (reference.width != test.width || reference.height != test.height)
    throw DataError("metric: image sizes differ (" + std::to_string(reference.width) + "x" +
                    std::to_string(reference.height) + " vs " + std::to_string(test.width) + "x" +
                    std::to_string(test.height) + ")");
  return plugin_firewall(*this, "evaluate", [&] { return do_evaluate(reference, test); });
}

namespace {

void check_execution_request(const ExecutionRequest& q) {
  if (q.width <= 0 || q.height <= 0)
    throw ConfigError("execute: canvas size " + std::to_string(q.width) + "x" + std::to_string(q.height) +
                      " must be positive");
  if (!(q.paper.width > 0) || !std::isfinite(q.paper.width) || !q.paper.centre.allFinite() ||
      !std::isfinite(q.paper.yaw))
    throw ConfigError("execute: the paper placement needs a finite centre and yaw and a width > 0 m");
  if (!(q.seconds_per_unit > 0) || !std::isfinite(q.seconds_per_unit))
    throw ConfigError("execute: seconds_per_unit must be a finite number > 0");
  if (!(q.brush_scale > 0) || !std::isfinite(q.brush_scale))
    throw ConfigError("execute: brush_scale must be a finite number > 0");
  if (q.strokes.empty()) throw DataError("execute: no strokes to write");
  for (std::size_t i = 0; i < q.strokes.size(); ++i) {
    const Trajectory& t = q.strokes[i];
    const std::string name = "execute: stroke " + std::to_string(i + 1);
    if (t.position.cols() != 2 || t.steps() < 2) throw DataError(name + " needs at least 2 steps of (u, v) positions");
    if (t.time.size() != t.steps() || t.covariance.size() != static_cast<std::size_t>(t.steps()))
      throw DataError(name + " needs one time stamp and one covariance per step");
    require_finite(t.position, name, " positions");
    require_finite(t.time, name, " time");
    for (Eigen::Index j = 1; j < t.time.size(); ++j)
      if (!(t.time[j] > t.time[j - 1]))
        throw DataError(name + ": time is not strictly increasing at step " + std::to_string(j));
    for (const auto& c : t.covariance) {
      if (c.rows() != 2 || c.cols() != 2) throw DataError(name + " covariances must be 2 x 2");
      require_finite(c, name, " covariance");
    }
    for (Eigen::Index j = 0; j < t.steps(); ++j) {
      const double u = t.position(j, 0), v = t.position(j, 1);
      if (u < -0.5 || u > q.width - 0.5 || v < -0.5 || v > q.height - 0.5)
        throw DataError(name + " leaves the paper at step " + std::to_string(j) + ": (u, v) = (" + std::to_string(u) +
                        ", " + std::to_string(v) + ") px is outside the " + std::to_string(q.width) + "x" +
                        std::to_string(q.height) + " px canvas");
    }
  }
}

void check_execution_result(const Executor& e, const ExecutionRequest& q, const ExecutionResult& r) {
  const auto fail = [&](const std::string& what) {
    throw AlgorithmError("plugin '" + e.label() + "' execute: invalid result: " + what);
  };
  const Eigen::Index n = r.steps(), j = r.joint_position.cols();
  if (n == 0 || !(r.dt > 0)) fail("no steps or a non-positive time step");
  if (r.tip.rows() != n || r.tip.cols() != 7 || r.tip_canvas.rows() != n || r.tip_canvas.cols() != 2 ||
      r.target_canvas.rows() != n || r.target_canvas.cols() != 2 || r.pressure.size() != n || r.width.size() != n ||
      r.contact.size() != n || r.stroke.size() != n || r.joint_position.rows() != n || r.joint_velocity.rows() != n ||
      r.joint_velocity.cols() != j)
    fail("per-step arrays of different lengths");
  if (static_cast<Eigen::Index>(r.joint_names.size()) != j || r.joint_limits.rows() != j ||
      r.joint_limits.cols() != 2 || r.velocity_limits.size() != j)
    fail("joint names or limits do not match the joint count");
  if (r.strokes.size() != q.strokes.size()) fail("not one executed stroke per requested stroke");
  for (const auto& s : r.strokes)
    if (s.first < 0 || s.last < s.first || s.last >= n) fail("a stroke's step range is outside the timeline");
  if (!r.tip.allFinite() || !r.pressure.allFinite() || !r.joint_position.allFinite() || !r.joint_velocity.allFinite() ||
      !r.width.allFinite())
    fail("non-finite values");
  if (r.written.width != q.width || r.written.height != q.height ||
      r.written.pixels.size() != static_cast<std::size_t>(q.width) * static_cast<std::size_t>(q.height))
    fail("the written image does not have the canvas size");
}

}  // namespace

ExecutionResult Executor::execute(const ExecutionRequest& request, const RunContext& ctx) const {
  check_execution_request(request);
  ExecutionResult r = plugin_firewall(*this, "execute", [&] { return do_execute(request, ctx); });
  check_execution_result(*this, request, r);
  return r;
}

}  // namespace inklearn
