// Deviation analysis (method.md §5 and §10; docs/time-and-deviation.md).
#include "inklearn/deviation/deviation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "inklearn/core/errors.hpp"

namespace inklearn {
namespace {

void check_inputs(const Trajectory& tr, const Eigen::Ref<const Eigen::MatrixXd>& samples,
                  const Eigen::Ref<const Eigen::VectorXd>& time, const Eigen::Ref<const Eigen::VectorXd>& l2,
                  const DeviationOptions& o) {
  const Eigen::Index steps = tr.steps();
  if (steps < 1 || tr.dim() != 2)
    throw DataError("deviation analysis: the trajectory must have >= 1 step of 2-D positions");
  if (tr.time.size() != steps || tr.covariance.size() != static_cast<std::size_t>(steps))
    throw DataError("deviation analysis: the trajectory needs one time stamp and one covariance per step (" +
                    std::to_string(tr.time.size()) + " times, " + std::to_string(tr.covariance.size()) +
                    " covariances, " + std::to_string(steps) + " steps)");
  if (!tr.position.allFinite() || !tr.time.allFinite())
    throw DataError("deviation analysis: non-finite trajectory position or time");
  for (Eigen::Index j = 0; j < steps; ++j) {
    const auto& c = tr.covariance[static_cast<std::size_t>(j)];
    if (c.rows() != 2 || c.cols() != 2 || !c.allFinite())
      throw DataError("deviation analysis: covariance of step " + std::to_string(j) + " is not a finite 2 x 2 matrix");
    if (j > 0 && tr.time[j] < tr.time[j - 1])
      throw DataError("deviation analysis: trajectory time decreases at step " + std::to_string(j));
  }
  if (samples.rows() == 0 || samples.cols() != 2 || !samples.allFinite())
    throw DataError("deviation analysis: samples must be a non-empty, finite N x 2 matrix");
  if (time.size() != samples.rows() || !time.allFinite())
    throw DataError("deviation analysis: " + std::to_string(time.size()) + " finite sample times expected for " +
                    std::to_string(samples.rows()) + " samples");
  if (o.l2_source == L2Source::kComponent &&
      (l2.size() != samples.rows() || !l2.allFinite() || (l2.size() > 0 && l2.minCoeff() < 0.0)))
    throw DataError("deviation analysis: l2_source \"component\" needs one finite L2 >= 0 per sample");
  if (!(o.window >= 0.0) || !std::isfinite(o.window)) throw ConfigError("deviation analysis: window must be >= 0");
  if (!(o.l2_search >= 0.0) || !std::isfinite(o.l2_search))
    throw ConfigError("deviation analysis: l2_search must be >= 0");
  if (o.smoothing < 1 || o.smoothing % 2 == 0)
    throw ConfigError("deviation analysis: smoothing must be an odd number >= 1");
  if (!(o.percentile >= 0.0 && o.percentile <= 100.0))
    throw ConfigError("deviation analysis: percentile must be in [0, 100]");
}

// Unit direction of the trajectory around segment/step `j` looking outwards for a non-zero
// displacement: pos[hi] - pos[lo] for the nearest lo <= j0, hi >= j1 that differ.
std::optional<Eigen::Vector2d> direction_around(const Eigen::MatrixXd& pos, Eigen::Index j0, Eigen::Index j1) {
  const Eigen::Index last = pos.rows() - 1;
  Eigen::Index lo = std::clamp<Eigen::Index>(j0, 0, last), hi = std::clamp<Eigen::Index>(j1, 0, last);
  while (true) {
    const Eigen::Vector2d d = (pos.row(hi) - pos.row(lo)).transpose();
    if (d.norm() > 1e-12) return d.normalized();
    if (lo == 0 && hi == last) return std::nullopt;
    lo = std::max<Eigen::Index>(lo - 1, 0);
    hi = std::min<Eigen::Index>(hi + 1, last);
  }
}

// L2 of each sample measured on the trajectory, and the time it is binned at. search > 0: the
// nearest point of the trajectory polyline among its segments within [t_n - search, t_n + search]
// (and that point's time); search = 0: the distance across the tangent at F(t_n) (and t_n).
Eigen::VectorXd l2_to_trajectory(const Trajectory& tr, const Eigen::Ref<const Eigen::MatrixXd>& samples,
                                 const Eigen::Ref<const Eigen::VectorXd>& time, double search,
                                 Eigen::VectorXd* sample_time) {
  const Eigen::Index steps = tr.steps();
  const double* t_begin = tr.time.data();
  Eigen::VectorXd out(samples.rows());
  sample_time->resize(samples.rows());
  for (Eigen::Index n = 0; n < samples.rows(); ++n) {
    const Eigen::Vector2d x = samples.row(n).transpose();
    const double t = std::clamp(time[n], tr.time[0], tr.time[steps - 1]);
    if (search > 0.0) {
      const Eigen::Index lo =
          std::max<Eigen::Index>(std::upper_bound(t_begin, t_begin + steps, t - search) - t_begin - 1, 0);
      const Eigen::Index hi =
          std::min<Eigen::Index>(std::lower_bound(t_begin, t_begin + steps, t + search) - t_begin, steps - 1);
      double best = (x - tr.position.row(lo).transpose()).norm(), best_t = tr.time[lo];
      for (Eigen::Index j = lo; j < hi; ++j) {
        const Eigen::Vector2d a = tr.position.row(j).transpose(), e = tr.position.row(j + 1).transpose() - a;
        const double len2 = e.squaredNorm();
        const double w = len2 > 0.0 ? std::clamp((x - a).dot(e) / len2, 0.0, 1.0) : 0.0;
        const double dist = (a + w * e - x).norm();
        if (dist < best) best = dist, best_t = tr.time[j] + w * (tr.time[j + 1] - tr.time[j]);
      }
      out[n] = best;
      (*sample_time)[n] = best_t;
      continue;
    }
    Eigen::Index j = std::upper_bound(t_begin, t_begin + steps, t) - t_begin - 1;
    j = std::clamp<Eigen::Index>(j, 0, std::max<Eigen::Index>(steps - 2, 0));
    Eigen::Vector2d f = tr.position.row(j).transpose();
    if (j + 1 < steps && tr.time[j + 1] > tr.time[j]) {
      const double w = (t - tr.time[j]) / (tr.time[j + 1] - tr.time[j]);
      f += w * (tr.position.row(j + 1) - tr.position.row(j)).transpose();
    }
    const Eigen::Vector2d d = x - f;
    const auto tangent = direction_around(tr.position, j, j + 1);
    out[n] = tangent ? std::abs(d[0] * (*tangent)[1] - d[1] * (*tangent)[0]) : d.norm();
    (*sample_time)[n] = time[n];
  }
  return out;
}

double window_statistic(std::vector<double>& v, const DeviationOptions& o) {
  switch (o.statistic) {
    case WidthStatistic::kMax:
      return *std::max_element(v.begin(), v.end());
    case WidthStatistic::kRms: {
      const double ms = std::inner_product(v.begin(), v.end(), v.begin(), 0.0) / static_cast<double>(v.size());
      return std::sqrt(3.0 * ms);
    }
    case WidthStatistic::kPercentile:
      break;
  }
  std::sort(v.begin(), v.end());
  const double pos = o.percentile / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// L2(t) per step: the windowed statistic, empty windows filled from the nearest step in time.
Eigen::VectorXd windowed_l2(const Eigen::VectorXd& step_time, const Eigen::Ref<const Eigen::VectorXd>& time,
                            const Eigen::VectorXd& l2, const DeviationOptions& o, int* filled) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(time.size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return time[a] < time[b]; });
  std::vector<double> sorted_t(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) sorted_t[i] = time[order[i]];
  const Eigen::Index steps = step_time.size();
  Eigen::VectorXd out(steps);
  std::vector<bool> has(static_cast<std::size_t>(steps), false);
  std::vector<double> scratch;
  for (Eigen::Index j = 0; j < steps; ++j) {
    const auto lo = std::lower_bound(sorted_t.begin(), sorted_t.end(), step_time[j] - o.window) - sorted_t.begin();
    const auto hi = std::upper_bound(sorted_t.begin(), sorted_t.end(), step_time[j] + o.window) - sorted_t.begin();
    if (lo == hi) continue;
    scratch.clear();
    for (auto i = lo; i < hi; ++i) scratch.push_back(l2[order[static_cast<std::size_t>(i)]]);
    out[j] = window_statistic(scratch, o);
    has[static_cast<std::size_t>(j)] = true;
  }
  *filled = static_cast<int>(std::count(has.begin(), has.end(), false));
  if (*filled == steps) throw DataError("deviation analysis: no sample lies within the trajectory's time windows");
  // Nearest filled step before and after each empty one, by time.
  std::vector<Eigen::Index> prev(static_cast<std::size_t>(steps), -1), next(static_cast<std::size_t>(steps), -1);
  for (Eigen::Index j = 0, p = -1; j < steps; ++j) {
    if (has[static_cast<std::size_t>(j)]) p = j;
    prev[static_cast<std::size_t>(j)] = p;
  }
  for (Eigen::Index j = steps - 1, q = -1; j >= 0; --j) {
    if (has[static_cast<std::size_t>(j)]) q = j;
    next[static_cast<std::size_t>(j)] = q;
  }
  for (Eigen::Index j = 0; j < steps; ++j) {
    if (has[static_cast<std::size_t>(j)]) continue;
    const Eigen::Index p = prev[static_cast<std::size_t>(j)], q = next[static_cast<std::size_t>(j)];
    const bool take_prev = q < 0 || (p >= 0 && step_time[j] - step_time[p] <= step_time[q] - step_time[j]);
    out[j] = out[take_prev ? p : q];
  }
  return out;
}

Eigen::VectorXd moving_average(const Eigen::VectorXd& v, int taps) {
  const Eigen::Index half = taps / 2, n = v.size();
  Eigen::VectorXd out(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index lo = std::max<Eigen::Index>(0, j - half), hi = std::min<Eigen::Index>(n - 1, j + half);
    out[j] = v.segment(lo, hi - lo + 1).mean();
  }
  return out;
}

// Eq. 29 with the width eigenvalue replaced: returns R D_new R^T.
Eigen::MatrixXd rescale(const Eigen::MatrixXd& sigma, const std::optional<Eigen::Vector2d>& tangent, double width_var,
                        bool cap_along) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es;
  es.computeDirect(Eigen::Matrix2d(0.5 * (sigma + sigma.transpose())));
  const Eigen::Vector2d lambda = es.eigenvalues();
  Eigen::Vector2d width_dir, along_dir;
  double along = 0.0;
  const bool isotropic = lambda[1] - lambda[0] <= 1e-12 * std::max(std::abs(lambda[1]), 1e-300);
  if (tangent && isotropic) {
    along_dir = *tangent;
    width_dir = Eigen::Vector2d(-along_dir[1], along_dir[0]);
    along = lambda[1];
  } else {
    // Without a tangent (a trajectory that never moves) the smaller eigenvalue is the width.
    const int w =
        tangent && std::abs(es.eigenvectors().col(1).dot(*tangent)) < std::abs(es.eigenvectors().col(0).dot(*tangent))
            ? 1
            : 0;
    width_dir = es.eigenvectors().col(w);
    along_dir = es.eigenvectors().col(1 - w);
    along = lambda[1 - w];
  }
  along = std::max(along, 0.0);
  if (cap_along) along = std::min(along, width_var);
  return width_var * width_dir * width_dir.transpose() + along * along_dir * along_dir.transpose();
}

std::string string_option(const std::string& key, const nlohmann::json& value) {
  if (!value.is_string()) throw ConfigError("deviation option '" + key + "' must be a string, got " + value.dump());
  return value.get<std::string>();
}

}  // namespace

DeviationOptions DeviationOptions::from_json(const nlohmann::json& j) {
  DeviationOptions o;
  if (j.is_null()) return o;
  if (!j.is_object()) throw ConfigError("deviation analysis options must be a JSON object");
  for (const auto& [key, value] : j.items()) {
    const std::string where = "deviation option '" + key + "'";
    const nlohmann::json& given = value;  // clang 14 cannot capture a structured binding
    auto bad = [&](const char* expected) {
      return ConfigError(where + " must be " + expected + ", got " + given.dump());
    };
    if (key == "l2_source") {
      const std::string v = string_option(key, value);
      if (v == "trajectory")
        o.l2_source = L2Source::kTrajectory;
      else if (v == "component")
        o.l2_source = L2Source::kComponent;
      else
        throw bad("\"trajectory\" or \"component\"");
    } else if (key == "statistic") {
      const std::string v = string_option(key, value);
      if (v == "max")
        o.statistic = WidthStatistic::kMax;
      else if (v == "percentile")
        o.statistic = WidthStatistic::kPercentile;
      else if (v == "rms")
        o.statistic = WidthStatistic::kRms;
      else
        throw bad("\"max\", \"percentile\" or \"rms\"");
    } else if (key == "width_convention") {
      const std::string v = string_option(key, value);
      if (v == "consistent")
        o.convention = WidthConvention::kConsistent;
      else if (v == "paper")
        o.convention = WidthConvention::kPaper;
      else
        throw bad("\"consistent\" or \"paper\"");
    } else if (key == "percentile" || key == "window" || key == "l2_search") {
      if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0.0 ||
          (key == "percentile" && value.get<double>() > 100.0))
        throw bad(key == "percentile" ? "a number in [0, 100]" : "a finite number >= 0");
      (key == "percentile" ? o.percentile : key == "window" ? o.window : o.l2_search) = value.get<double>();
    } else if (key == "smoothing") {
      if (!value.is_number_integer() || value.get<long>() < 1 || value.get<long>() % 2 == 0 || value.get<long>() > 1001)
        throw bad("an odd integer in [1, 1001]");
      o.smoothing = value.get<int>();
    } else if (key == "da_cap_along") {
      if (!value.is_boolean()) throw bad("true or false");
      o.cap_along = value.get<bool>();
    } else {
      throw ConfigError("unknown " + where +
                        " (known: l2_source, l2_search, statistic, percentile, window, smoothing, width_convention, "
                        "da_cap_along)");
    }
  }
  return o;
}

DeviationResult deviation_analysis(const Trajectory& trajectory, const Eigen::Ref<const Eigen::MatrixXd>& samples,
                                   const Eigen::Ref<const Eigen::VectorXd>& time,
                                   const Eigen::Ref<const Eigen::VectorXd>& l2, const DeviationOptions& options) {
  check_inputs(trajectory, samples, time, l2, options);
  DeviationResult r;
  if (options.l2_source == L2Source::kComponent) {
    r.sample_l2 = l2;
    r.sample_time = time;
  } else {
    r.sample_l2 = l2_to_trajectory(trajectory, samples, time, options.l2_search, &r.sample_time);
  }
  r.half_width = moving_average(windowed_l2(trajectory.time, r.sample_time, r.sample_l2, options, &r.filled_steps),
                                options.smoothing);
  r.width_variance = options.convention == WidthConvention::kConsistent
                         ? Eigen::VectorXd(r.half_width.array().square() / 3.0)
                         : Eigen::VectorXd((r.half_width.array() / 3.0).square());
  r.trajectory = trajectory;
  for (Eigen::Index j = 0; j < trajectory.steps(); ++j) {
    auto& sigma = r.trajectory.covariance[static_cast<std::size_t>(j)];
    sigma = rescale(sigma, direction_around(trajectory.position, j - 1, j + 1), r.width_variance[j], options.cap_along);
  }
  return r;
}

}  // namespace inklearn
