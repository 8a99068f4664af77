// Learning one stroke: mixture fit, time encoding, regression on t, deviation analysis, the DMP
// and its generalisation (docs/character-pipeline.md).
#include <cmath>
#include <cstdio>
#include <sstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/trajectory_metrics.hpp"
#include "pipelines/character/character.hpp"

namespace inklearn::host::character {
namespace {

double path_length(const Eigen::MatrixXd& p) {
  double s = 0.0;
  for (Eigen::Index i = 1; i < p.rows(); ++i) s += (p.row(i) - p.row(i - 1)).norm();
  return s;
}

std::string stroke_name(int index) { return "stroke " + std::to_string(index + 1); }

/// Most query times a stroke's regression takes (as /character/regression/steps allows).
constexpr double kMaxRegressionSteps = 1e6;

/// The stroke's query count: `steps`, or one query every `step` over its duration.
int regression_steps(double duration, const Options& o) {
  if (o.steps) return *o.steps;
  const double steps = std::max(3.0, std::ceil(duration / o.step - 1e-9) + 1.0);
  if (!(steps <= kMaxRegressionSteps)) {
    std::ostringstream msg;
    msg << "/character/regression/step: a stroke of duration " << duration << " queried every " << o.step << " needs "
        << steps << " query times; at most 1e6 (use a larger step, or set steps)";
    throw ConfigError(msg.str());
  }
  return static_cast<int>(steps);
}

Trajectory regress(const StrokeRegression& r, const Options& o, const Plugins& plugins) {
  const double duration = r.time.diagnostics.duration;
  const int steps = regression_steps(duration, o);
  auto regressor =
      plugins.registry->create_as<Regressor>(plugins.regressor.id, plugins.regressor.params, "/regressor/params");
  RegressionQuery q;
  q.model = &r.joint;
  q.input_dims = {0};
  q.output_dims = {1, 2};
  q.inputs = Eigen::VectorXd::LinSpaced(steps, 0.0, duration);
  q.timeline = &r.time.timeline;
  RegressionResult g = regressor->predict(q);
  if (g.mean.rows() != steps || g.mean.cols() != 2 || static_cast<int>(g.covariance.size()) != steps)
    throw AlgorithmError(regressor->label() + " returned " + std::to_string(g.mean.rows()) + " x " +
                         std::to_string(g.mean.cols()) + " means for " + std::to_string(steps) + " queries");
  Trajectory t;
  t.time = q.inputs.col(0);
  t.position = std::move(g.mean);
  t.covariance = std::move(g.covariance);
  return t;
}

// The covariances of `source` at times t' / time_scale of `target`'s steps, times k^2.
std::vector<Eigen::MatrixXd> scaled_covariances(const Trajectory& source, const Eigen::VectorXd& target_time,
                                                double time_scale, double k) {
  Eigen::MatrixXd entries(source.steps(), 3);
  for (Eigen::Index i = 0; i < source.steps(); ++i) {
    const Eigen::MatrixXd& c = source.covariance[static_cast<std::size_t>(i)];
    entries.row(i) << c(0, 0), 0.5 * (c(0, 1) + c(1, 0)), c(1, 1);
  }
  const double t0 = source.time[0];
  const Eigen::VectorXd at = ((target_time.array() - t0) / time_scale + t0).matrix();
  const Eigen::MatrixXd e = interpolate(source.time, entries, at);
  std::vector<Eigen::MatrixXd> out;
  out.reserve(static_cast<std::size_t>(e.rows()));
  for (Eigen::Index i = 0; i < e.rows(); ++i) {
    Eigen::Matrix2d c;
    c << e(i, 0), e(i, 1), e(i, 1), e(i, 2);
    out.emplace_back(k * k * c);
  }
  return out;
}

void check_rollout(const Trajectory& t, const MovementPrimitive& p, const std::string& what) {
  if (t.steps() < 2 || t.dim() != 2 || t.time.size() != t.steps() || !t.position.allFinite())
    throw AlgorithmError(p.label() + " returned a " + what + " that is not a finite 2-D trajectory");
}

void learn_primitive(StrokeResult& r, const Options& o, const Plugins& plugins, const Eigen::Vector2d& centre,
                     const RunContext& ctx) {
  auto dmp = plugins.registry->create_as<MovementPrimitive>(plugins.primitive.id, plugins.primitive.params,
                                                            "/primitive/params");
  dmp->learn(r.learnt, ctx);
  r.dmp_parameters = dmp->parameters();
  r.reproduction = dmp->rollout(RolloutSpec{});
  check_rollout(r.reproduction, *dmp, "reproduction");
  const Eigen::MatrixXd at_learnt = interpolate(r.reproduction.time, r.reproduction.position, r.learnt.time);
  r.dmp_max_error = (at_learnt - r.learnt.position).rowwise().norm().maxCoeff();
  const Eigen::Vector2d start = r.learnt.position.row(0).transpose();
  const Eigen::Vector2d end = r.learnt.position.row(r.learnt.steps() - 1).transpose();
  r.dmp_end_error = (r.reproduction.position.row(r.reproduction.steps() - 1).transpose() - end).norm();

  // One-point perspective about the centre (paper Fig. 7): p' = C + k (p - C).
  r.new_start = centre + o.scale * (start - centre);
  r.new_end = centre + o.scale * (end - centre);
  RolloutSpec spec;
  spec.start = r.new_start;
  spec.goal = r.new_end;
  spec.time_scale = o.time_scale;
  r.generalised = dmp->rollout(spec);
  check_rollout(r.generalised, *dmp, "generalised rollout");
  r.generalised.covariance = scaled_covariances(r.learnt, r.generalised.time, o.time_scale, o.scale);
  r.generalised_start_error = (r.generalised.position.row(0).transpose() - r.new_start).norm();
  r.generalised_end_error = (r.generalised.position.row(r.generalised.steps() - 1).transpose() - r.new_end).norm();
}

// Every value the time encoding, joint model and regression of stroke r depend on besides its
// samples and median (FitCache::regression): its fit's plugin, parameters and seed, and the
// settings of the three steps (doubles in hexadecimal, exact).
std::string regression_key(const StrokeResult& r, const Options& o, const Plugins& plugins, const RunContext& ctx) {
  const TimeEncodingOptions& t = o.time_encoding;
  char numbers[256];  // at most 4 x 24 (%a) + 5 x 11 (%d) + 8 spaces: never truncated
  std::snprintf(numbers, sizeof numbers, "%d %d %a %a %d %a %d %d %a", static_cast<int>(t.ordering),
                static_cast<int>(t.offsets), t.duration, t.min_time_var, o.steps ? *o.steps : -1, o.step,
                static_cast<int>(o.model), o.em_iterations, o.joint_reg);
  return plugins.mixture.id + '\n' + std::to_string(ctx.seed) + '\n' + r.fit_params.dump() + '\n' +
         plugins.regressor.id + '\n' + plugins.regressor.params.dump() + '\n' + numbers;
}

}  // namespace

StrokeResult learn_stroke(int index, const Stroke& stroke, const Options& options, const Plugins& plugins,
                          const Eigen::Vector2d& centre, const RunContext& ctx, StageTimes& seconds) {
  StrokeResult r;
  r.index = index;
  r.stroke = stroke;
  StageClock clock(seconds);
  fit_stroke_mixture(r, options, plugins, ctx);
  clock.lap("fit");

  // Time encoding, joint model and regression; taken from the study's cache when an earlier run
  // of the group did them with the same fit and settings (GMM+DA after GMM).
  const auto compute = [&] {
    StrokeRegression g;
    g.time = encode_time(stroke.samples, stroke.median, r.fit.mixture, r.fit.axes, options.time_encoding);
    if (!(g.time.diagnostics.duration > 0.0))
      throw DataError(stroke_name(index) + ": its " + std::to_string(stroke.samples.rows()) +
                      (stroke.samples.rows() == 1 ? " sample encodes" : " samples encode") +
                      " no time span (a dot); raise character.min_stroke_samples to leave it out");
    clock.lap("time_encoding");
    g.joint = joint_model(options.model, stroke.samples, r.fit, g.time, options.em_iterations, options.joint_reg);
    g.regression = regress(g, options, plugins);
    return g;
  };
  StrokeRegression g = plugins.fits ? plugins.fits->regression(regression_key(r, options, plugins, ctx), stroke.samples,
                                                               stroke.median, compute)
                                    : compute();
  r.time = std::move(g.time);
  r.joint = std::move(g.joint);
  r.regression = std::move(g.regression);
  clock.lap("regression");

  if (options.deviation) {
    r.deviation =
        deviation_analysis(r.regression, stroke.samples, r.time.time, r.fit.axes.l2, options.deviation_options);
    r.learnt = r.deviation->trajectory;
  } else {
    r.learnt = r.regression;
  }
  r.length = path_length(r.learnt.position);
  clock.lap("deviation");

  learn_primitive(r, options, plugins, centre, ctx);
  clock.lap("dmp");
  return r;
}

}  // namespace inklearn::host::character
