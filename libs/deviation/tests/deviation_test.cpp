// Tests of deviation analysis (core/deviation.hpp) on a synthetic stroke: an arc drawn with a
// known half-width as pixels, its exact centre line as the regressed trajectory (time = arc
// length) and a GMR-like covariance sequence (a long along-track and a wrong across-track
// eigenvalue), so the width can only come from the samples.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "inklearn/core/errors.hpp"
#include "inklearn/deviation/deviation.hpp"

using inklearn::DeviationOptions;
using inklearn::DeviationResult;
using inklearn::Trajectory;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadius = 60.0, kHalfWidth = 5.0, kAlong = 1300.0, kAcross = 30.0;
const Eigen::Vector2d kCentre(100.3, 100.6);

double arc_length() { return kPi * kRadius; }  // half circle
Eigen::Vector2d arc_point(double s) {
  const double a = kPi + s / kRadius;
  return kCentre + kRadius * Eigen::Vector2d(std::cos(a), std::sin(a));
}
Eigen::Vector2d arc_tangent(double s) {
  const double a = kPi + s / kRadius;
  return Eigen::Vector2d(-std::sin(a), std::cos(a));
}

// The pixels within kHalfWidth of the arc (flat ends), their true time (arc length of the foot
// point) and distance to the centre line.
struct Stroke {
  Eigen::MatrixXd pixels;
  Eigen::VectorXd time;
  Eigen::VectorXd distance;
};

Stroke drawn_arc() {
  std::vector<double> u, v, t, dist;
  for (int row = 0; row < 200; ++row)
    for (int col = 0; col < 200; ++col) {
      const Eigen::Vector2d d = Eigen::Vector2d(col, row) - kCentre;
      double a = std::atan2(d[1], d[0]);
      if (a < 0) a += 2.0 * kPi;
      const double r = d.norm();
      if (a < kPi || std::abs(r - kRadius) > kHalfWidth) continue;
      u.push_back(col), v.push_back(row), t.push_back((a - kPi) * kRadius), dist.push_back(std::abs(r - kRadius));
    }
  Stroke s;
  const auto n = static_cast<Eigen::Index>(u.size());
  s.pixels.resize(n, 2);
  s.time.resize(n);
  s.distance.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    s.pixels.row(i) << u[k], v[k];
    s.time[i] = t[k];
    s.distance[i] = dist[k];
  }
  return s;
}

// The centre line at 0.5 px steps over [first, last] of arc length, with the covariance
// R diag(kAlong, kAcross) R^T along the tangent (GMR-like).
Trajectory centre_line(double first = 0.0, double last = arc_length()) {
  const int steps = static_cast<int>((last - first) / 0.5) + 1;
  Trajectory tr;
  tr.time.resize(steps);
  tr.position.resize(steps, 2);
  for (int j = 0; j < steps; ++j) {
    const double s = first + (last - first) * j / (steps - 1);
    const Eigen::Vector2d g = arc_tangent(s), n(-g[1], g[0]);
    tr.time[j] = s;
    tr.position.row(j) = arc_point(s).transpose();
    tr.covariance.push_back(kAlong * g * g.transpose() + kAcross * n * n.transpose());
  }
  return tr;
}

// Brush half-width sqrt(3 * variance across the track) per step, on the interior steps (two
// half-widths away from the ends, where the windows are full).
std::vector<double> brush_half_widths(const DeviationResult& r) {
  std::vector<double> out;
  for (Eigen::Index j = 0; j < r.trajectory.steps(); ++j) {
    const double s = r.trajectory.time[j];
    if (s < 2.0 * kHalfWidth || s > arc_length() - 2.0 * kHalfWidth) continue;
    const Eigen::Vector2d g = arc_tangent(s), n(-g[1], g[0]);
    out.push_back(std::sqrt(3.0 * n.dot(r.trajectory.covariance[static_cast<std::size_t>(j)] * n)));
  }
  return out;
}

double along_variance(const DeviationResult& r, Eigen::Index j) {
  const Eigen::Vector2d g = arc_tangent(r.trajectory.time[j]);
  return g.dot(r.trajectory.covariance[static_cast<std::size_t>(j)] * g);
}

}  // namespace

TEST_CASE("deviation analysis recovers the drawn half-width within 10 % (sqrt(3 Sigma) brush)") {
  const Stroke s = drawn_arc();
  const Trajectory tr = centre_line();
  for (const auto statistic : {inklearn::WidthStatistic::kMax, inklearn::WidthStatistic::kRms}) {
    DeviationOptions o;
    o.statistic = statistic;
    const DeviationResult r = inklearn::deviation_analysis(tr, s.pixels, s.time, Eigen::VectorXd(), o);
    const std::vector<double> hw = brush_half_widths(r);
    REQUIRE(hw.size() > 300);
    const auto [lo, hi] = std::minmax_element(hw.begin(), hw.end());
    INFO("statistic " << static_cast<int>(statistic) << ": brush half-width in [" << *lo << ", " << *hi << "], drawn "
                      << kHalfWidth);
    CHECK(*lo > 0.9 * kHalfWidth);
    CHECK(*hi < 1.1 * kHalfWidth);
    CHECK(r.filled_steps == 0);
    // The width direction is across the track; the along-track eigenvalue is capped at it.
    for (Eigen::Index j = 0; j < r.trajectory.steps(); ++j) {
      CHECK(along_variance(r, j) <= r.width_variance[j] * (1.0 + 1e-9));
      CHECK(std::sqrt(3.0 * r.width_variance[j]) == Approx(r.half_width[j]));
    }
  }
}

TEST_CASE("L2 measured to the trajectory equals the distance to the centre line") {
  const Stroke s = drawn_arc();
  const DeviationResult r = inklearn::deviation_analysis(centre_line(), s.pixels, s.time, Eigen::VectorXd());
  CHECK((r.sample_l2 - s.distance).cwiseAbs().maxCoeff() < 0.01);
}

TEST_CASE("with a search window, L2 is the distance to the nearest trajectory point and the sample is re-timed") {
  const Stroke s = drawn_arc();
  Eigen::VectorXd shifted = s.time;
  for (Eigen::Index n = 0; n < shifted.size(); ++n) shifted[n] += (n % 2 == 0 ? 3.0 : -3.0);  // along-track error
  DeviationOptions o;
  o.l2_search = 8.0;
  const DeviationResult r = inklearn::deviation_analysis(centre_line(), s.pixels, shifted, Eigen::VectorXd(), o);
  CHECK((r.sample_l2 - s.distance).cwiseAbs().maxCoeff() < 0.01);
  CHECK((r.sample_time - s.time).cwiseAbs().maxCoeff() < 0.05);  // time interpolated along 0.5-px chords
  const DeviationResult at_tn = inklearn::deviation_analysis(centre_line(), s.pixels, shifted, Eigen::VectorXd());
  CHECK(at_tn.sample_time == shifted);
  CHECK((at_tn.sample_l2 - s.distance).cwiseAbs().maxCoeff() > 0.05);  // the tangent at the wrong place
}

TEST_CASE("component L2 source uses the given distances") {
  const Stroke s = drawn_arc();
  DeviationOptions o;
  o.l2_source = inklearn::L2Source::kComponent;
  const Eigen::VectorXd doubled = 2.0 * s.distance;
  const DeviationResult r = inklearn::deviation_analysis(centre_line(), s.pixels, s.time, doubled, o);
  CHECK(r.sample_l2 == doubled);
  for (double hw : brush_half_widths(r)) CHECK(hw == Approx(2.0 * kHalfWidth).epsilon(0.1));
  CHECK_THROWS_AS(inklearn::deviation_analysis(centre_line(), s.pixels, s.time, Eigen::VectorXd(), o),
                  inklearn::DataError);
}

TEST_CASE("paper convention (L2/3)^2 draws 0.58 of the half-width; without the cap the along-track variance stays") {
  const Stroke s = drawn_arc();
  const Trajectory tr = centre_line();
  DeviationOptions consistent, paper;
  paper.convention = inklearn::WidthConvention::kPaper;
  paper.cap_along = false;
  const DeviationResult a = inklearn::deviation_analysis(tr, s.pixels, s.time, Eigen::VectorXd(), consistent);
  const DeviationResult b = inklearn::deviation_analysis(tr, s.pixels, s.time, Eigen::VectorXd(), paper);
  const auto ha = brush_half_widths(a), hb = brush_half_widths(b);
  for (std::size_t i = 0; i < ha.size(); ++i) CHECK(hb[i] == Approx(ha[i] / std::sqrt(3.0)));
  for (Eigen::Index j = 0; j < b.trajectory.steps(); ++j) CHECK(along_variance(b, j) == Approx(kAlong));
}

TEST_CASE("percentile statistic lies between the median and the max") {
  const Stroke s = drawn_arc();
  DeviationOptions p95, p50, mx;
  p95.statistic = p50.statistic = inklearn::WidthStatistic::kPercentile;
  p50.percentile = 50.0;
  p95.smoothing = p50.smoothing = mx.smoothing = 1;
  const Trajectory tr = centre_line();
  const auto r95 = inklearn::deviation_analysis(tr, s.pixels, s.time, Eigen::VectorXd(), p95);
  const auto r50 = inklearn::deviation_analysis(tr, s.pixels, s.time, Eigen::VectorXd(), p50);
  const auto rmx = inklearn::deviation_analysis(tr, s.pixels, s.time, Eigen::VectorXd(), mx);
  CHECK((r95.half_width.array() <= rmx.half_width.array() + 1e-12).all());
  CHECK((r50.half_width.array() <= r95.half_width.array() + 1e-12).all());
  CHECK(r50.half_width.mean() == Approx(0.5 * kHalfWidth).epsilon(0.1));
}

TEST_CASE("empty windows take the nearest window's width; isotropic covariances use the tangent frame") {
  const Stroke s = drawn_arc();
  Trajectory tr = centre_line(-20.0, arc_length() + 20.0);  // 20 px beyond the ink at both ends
  for (auto& c : tr.covariance) c = 4.0 * Eigen::Matrix2d::Identity();
  DeviationOptions o;
  o.cap_along = false;
  o.smoothing = 1;
  const DeviationResult r = inklearn::deviation_analysis(tr, s.pixels, s.time, Eigen::VectorXd(), o);
  CHECK(r.filled_steps > 70);
  // The first and last steps whose window reaches the ink lend their width to the steps beyond.
  Eigen::Index first = 0, last = tr.steps() - 1;
  while (tr.time[first] + o.window < s.time.minCoeff()) ++first;
  while (tr.time[last] - o.window > s.time.maxCoeff()) --last;
  CHECK(r.half_width[0] == r.half_width[first]);
  CHECK(r.half_width[tr.steps() - 1] == r.half_width[last]);
  for (Eigen::Index j = 0; j < tr.steps(); ++j) {
    const Eigen::Vector2d g = arc_tangent(tr.time[j]), n(-g[1], g[0]);
    const auto& c = r.trajectory.covariance[static_cast<std::size_t>(j)];
    CHECK(g.dot(c * g) == Approx(4.0).epsilon(1e-4));  // one-sided tangent at the ends
    CHECK(n.dot(c * n) == Approx(r.width_variance[j]).epsilon(1e-4));
  }
}

TEST_CASE("a trajectory of one step still gets a width") {
  const Stroke s = drawn_arc();
  Trajectory tr;
  tr.time = Eigen::VectorXd::Constant(1, 50.0);
  tr.position = arc_point(50.0).transpose();
  tr.covariance = {Eigen::Matrix2d::Identity()};
  const DeviationResult r = inklearn::deviation_analysis(tr, s.pixels, s.time, Eigen::VectorXd());
  CHECK(std::isfinite(r.half_width[0]));
  CHECK(r.trajectory.covariance[0].allFinite());
}

TEST_CASE("deviation analysis rejects inconsistent input and options") {
  const Stroke s = drawn_arc();
  const Trajectory tr = centre_line();
  CHECK_THROWS_AS(inklearn::deviation_analysis(tr, s.pixels, s.time.head(3), Eigen::VectorXd()), inklearn::DataError);
  Trajectory backwards = tr;
  backwards.time[5] = -1.0;
  CHECK_THROWS_AS(inklearn::deviation_analysis(backwards, s.pixels, s.time, Eigen::VectorXd()), inklearn::DataError);
  Trajectory no_cov = tr;
  no_cov.covariance.clear();
  CHECK_THROWS_AS(inklearn::deviation_analysis(no_cov, s.pixels, s.time, Eigen::VectorXd()), inklearn::DataError);
  const Eigen::VectorXd far = Eigen::VectorXd::Constant(s.time.size(), 1e6);
  CHECK_THROWS_AS(inklearn::deviation_analysis(tr, s.pixels, far, Eigen::VectorXd()), inklearn::DataError);
  DeviationOptions even;
  even.smoothing = 4;
  CHECK_THROWS_AS(inklearn::deviation_analysis(tr, s.pixels, s.time, Eigen::VectorXd(), even), inklearn::ConfigError);
}

TEST_CASE("deviation options from JSON") {
  const auto o = DeviationOptions::from_json({{"l2_source", "component"},
                                              {"statistic", "percentile"},
                                              {"percentile", 90},
                                              {"window", 2.0},
                                              {"l2_search", 6.0},
                                              {"smoothing", 3},
                                              {"width_convention", "paper"},
                                              {"da_cap_along", false}});
  CHECK(o.l2_source == inklearn::L2Source::kComponent);
  CHECK(o.statistic == inklearn::WidthStatistic::kPercentile);
  CHECK(o.percentile == 90.0);
  CHECK(o.window == 2.0);
  CHECK(o.l2_search == 6.0);
  CHECK(o.smoothing == 3);
  CHECK(o.convention == inklearn::WidthConvention::kPaper);
  CHECK_FALSE(o.cap_along);
  CHECK(DeviationOptions::from_json(nullptr).cap_along);
  CHECK_THROWS_AS(DeviationOptions::from_json({{"smoothing", 4}}), inklearn::ConfigError);
  CHECK_THROWS_AS(DeviationOptions::from_json({{"statistic", "mean"}}), inklearn::ConfigError);
  CHECK_THROWS_AS(DeviationOptions::from_json({{"cap_along", true}}), inklearn::ConfigError);
  CHECK_THROWS_AS(DeviationOptions::from_json({{"l2_search", -1.0}}), inklearn::ConfigError);
}
