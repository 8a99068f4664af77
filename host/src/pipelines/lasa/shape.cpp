// Learning one LASA shape and measuring the result (see lasa.hpp).
#include <string>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/trajectory_metrics.hpp"
#include "io/json_point.hpp"
#include "pipelines/lasa/lasa.hpp"

namespace inklearn::host::lasa {
namespace {

Eigen::MatrixXd stack_samples(const LasaShape& shape) {
  Eigen::Index rows = 0;
  for (const auto& d : shape.demos) rows += d.time.size();
  Eigen::MatrixXd x(rows, 3);
  Eigen::Index r = 0;
  for (const auto& d : shape.demos) {
    x.block(r, 0, d.time.size(), 1) = d.time;
    x.block(r, 1, d.time.size(), 2) = d.position;
    r += d.time.size();
  }
  return x;
}

RegressionResult regress(const Regressor& regressor, const Mixture& mixture, const Eigen::VectorXd& times) {
  RegressionQuery q;
  q.model = &mixture;
  q.input_dims = {0};
  q.output_dims = {1, 2};
  q.inputs = times;
  RegressionResult r = regressor.predict(q);
  if (r.mean.rows() != times.size() || r.mean.cols() != 2 ||
      static_cast<Eigen::Index>(r.covariance.size()) != times.size())
    throw AlgorithmError("regressor returned " + std::to_string(r.mean.rows()) + " x " + std::to_string(r.mean.cols()) +
                         " means and " + std::to_string(r.covariance.size()) + " covariances for " +
                         std::to_string(times.size()) + " queries; expected " + std::to_string(times.size()) + " x 2");
  return r;
}

nlohmann::json distances(const Eigen::MatrixXd& timed_estimate, const Eigen::MatrixXd& path,
                         const Eigen::MatrixXd& reference) {
  const DtwResult d = dtw(path, reference);
  return {{"rmse", rmse(timed_estimate, reference)},
          {"dtw", d.distance},
          {"dtw_mean", d.mean_cost},
          {"dtw_path_length", d.path_length}};
}

// RMSE (at equal times) and DTW of an estimate to every demo, their averages, and to the demo mean.
// `at_time(t)` gives the estimate at the times t.
template <class AtTime>
nlohmann::json compare(const LasaShape& shape, const ShapeResult& r, const Eigen::MatrixXd& path, AtTime at_time) {
  nlohmann::json per_demo = nlohmann::json::array();
  double sum_rmse = 0.0, sum_dtw = 0.0, sum_dtw_mean = 0.0;
  for (std::size_t i = 0; i < shape.demos.size(); ++i) {
    const auto& d = shape.demos[i];
    nlohmann::json m = distances(at_time(d.time), path, d.position);
    sum_rmse += m["rmse"].get<double>();
    sum_dtw += m["dtw"].get<double>();
    sum_dtw_mean += m["dtw_mean"].get<double>();
    m["demo"] = i + 1;
    per_demo.push_back(m);
  }
  const double n = static_cast<double>(shape.demos.size());
  return {{"to_demo_mean", distances(at_time(r.demo_mean_time), path, r.demo_mean)},
          {"to_demos_average", {{"rmse", sum_rmse / n}, {"dtw", sum_dtw / n}, {"dtw_mean", sum_dtw_mean / n}}},
          {"to_demos", per_demo}};
}

}  // namespace

LasaShape with_normalised_time(const LasaShape& shape) {
  double mean_duration = 0.0;
  for (const auto& d : shape.demos)
    mean_duration += (d.time[d.time.size() - 1] - d.time[0]) / static_cast<double>(shape.demos.size());
  LasaShape out = shape;
  for (auto& d : out.demos) {
    const double t0 = d.time[0];
    d.time = (d.time.array() - t0) * (mean_duration / (d.time[d.time.size() - 1] - t0));
  }
  return out;
}

ShapeResult learn_shape(const LasaShape& shape, const Options& options, const Plugins& plugins, const RunContext& ctx) {
  ShapeResult r;
  r.samples = stack_samples(shape);
  r.fit = plugins.mixture->fit(r.samples, ctx);
  if (r.fit.mixture.dim() != 3)
    throw AlgorithmError(plugins.mixture->label() + " returned a " + std::to_string(r.fit.mixture.dim()) +
                         "-D mixture for (t, x, y) samples");

  const Eigen::Index t_len = shape.demos.front().time.size();
  r.demo_mean_time = Eigen::VectorXd::Zero(t_len);
  r.demo_mean = Eigen::MatrixXd::Zero(t_len, 2);
  for (const auto& d : shape.demos) {
    r.demo_mean_time += d.time / static_cast<double>(shape.demos.size());
    r.demo_mean += d.position / static_cast<double>(shape.demos.size());
  }

  const double duration = r.demo_mean_time[t_len - 1];
  r.gmr.time = Eigen::VectorXd::LinSpaced(options.steps, 0.0, duration);
  RegressionResult g = regress(*plugins.regressor, r.fit.mixture, r.gmr.time);
  r.gmr.position = std::move(g.mean);
  r.gmr.covariance = std::move(g.covariance);

  plugins.primitive->learn(r.gmr, ctx);
  r.reproduction = plugins.primitive->rollout(RolloutSpec{});

  if (options.start_offset) {
    r.start_offset = *options.start_offset;
  } else {
    const Eigen::MatrixXd xy = r.samples.rightCols(2);
    r.start_offset = 0.1 * (xy.colwise().maxCoeff() - xy.colwise().minCoeff()).transpose();
  }
  RolloutSpec gen;
  gen.start = r.gmr.position.row(0).transpose() + r.start_offset;
  gen.time_scale = options.time_scale;
  r.generalised = plugins.primitive->rollout(gen);
  for (const Trajectory* t : {&r.reproduction, &r.generalised})
    if (t->steps() < 2 || t->dim() != 2 || t->time.size() != t->steps() || !t->position.allFinite())
      throw AlgorithmError(plugins.primitive->label() + " returned a rollout that is not a finite 2-D trajectory");
  return r;
}

nlohmann::json shape_metrics(const LasaShape& shape, const ShapeResult& r, const Regressor& regressor) {
  const Mixture& mixture = r.fit.mixture;
  const auto gmr_at = [&](const Eigen::VectorXd& t) { return regress(regressor, mixture, t).mean; };
  const auto repro_at = [&](const Eigen::VectorXd& t) {
    return interpolate(r.reproduction.time, r.reproduction.position, t);
  };

  // The 3-sigma tube: each demo point against the regression at that point's own time.
  nlohmann::json tube_per_demo = nlohmann::json::array();
  double inside = 0.0, total = 0.0;
  for (const auto& d : shape.demos) {
    const RegressionResult g = regress(regressor, mixture, d.time);
    const double f = tube_fraction(d.position, g.mean, g.covariance, 3.0);
    tube_per_demo.push_back(f);
    inside += f * static_cast<double>(d.time.size());
    total += static_cast<double>(d.time.size());
  }

  const Eigen::Vector2d goal = r.reproduction.position.row(r.reproduction.steps() - 1).transpose();
  const Eigen::Vector2d gmr_goal = r.gmr.position.row(r.gmr.steps() - 1).transpose();
  const Eigen::Vector2d gen_start = r.gmr.position.row(0).transpose() + r.start_offset;
  const Eigen::Vector2d gen_end = r.generalised.position.row(r.generalised.steps() - 1).transpose();

  nlohmann::json gmr = compare(shape, r, r.gmr.position, gmr_at);
  gmr["tube_3sigma_fraction"] = inside / total;
  gmr["tube_3sigma_fraction_per_demo"] = tube_per_demo;
  nlohmann::json repro = compare(shape, r, r.reproduction.position, repro_at);
  repro["to_gmr"] = distances(repro_at(r.gmr.time), r.reproduction.position, r.gmr.position);
  repro["goal_error"] = (goal - gmr_goal).norm();
  const DtwResult gen_vs_repro = dtw(r.generalised.position, r.reproduction.position);
  return {{"format", "inklearn.lasa-metrics"},
          {"format_version", 1},
          {"shape", shape.name},
          {"demos", shape.demos.size()},
          {"samples_per_demo", shape.demos.front().time.size()},
          {"steps", r.gmr.steps()},
          {"duration", r.gmr.time[r.gmr.steps() - 1]},
          {"mixture",
           {{"components", mixture.size()},
            {"iterations", r.fit.iterations},
            {"converged", r.fit.converged},
            {"log_likelihood", mixture.log_likelihood(r.samples)},
            {"seconds", r.fit.seconds}}},
          {"gmr", gmr},
          {"dmp_reproduction", repro},
          {"dmp_generalised",
           {{"start", json_point(gen_start)},
            {"start_offset", json_point(r.start_offset)},
            {"goal", json_point(gmr_goal)},
            {"start_error", (r.generalised.position.row(0).transpose() - gen_start).norm()},
            {"goal_error", (gen_end - gmr_goal).norm()},
            {"dtw_mean_to_reproduction", gen_vs_repro.mean_cost},
            {"duration", r.generalised.time[r.generalised.steps() - 1] - r.generalised.time[0]}}}};
}

}  // namespace inklearn::host::lasa
