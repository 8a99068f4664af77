// Tests of the "fgmr" regressor through the plugin boundary (PluginRegistry): exact axis tracing
// for single CURVED and LINEAR components, smooth blending of overlapping components with offset
// axes, the covariance conventions, the query conventions and errors, and the whole chain time
// encoding -> fgmr -> deviation analysis on a drawn arc.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "inklearn/core/curve_axis.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/regressor.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/core/mixture.hpp"
#include "inklearn/deviation/deviation.hpp"
#include "inklearn/test/plugins.hpp"
#include "inklearn/time_encoding/time_encoding.hpp"

using inklearn::Component;
using inklearn::ComponentTimeline;
using inklearn::Mixture;
using inklearn::RegressionQuery;
using inklearn::RegressionResult;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::shared_ptr<inklearn::Regressor> make_fgmr(const nlohmann::json& params = nlohmann::json::object()) {
  inklearn::PluginRegistry registry;
  registry.load_file(inklearn::test::plugin_file("fgmr"));
  return registry.create_as<inklearn::Regressor>("fgmr", params);
}

Eigen::Matrix2d rotation(double angle) {  // rows: the axis direction and its normal (det +1)
  Eigen::Matrix2d q;
  q << std::cos(angle), std::sin(angle), -std::sin(angle), std::cos(angle);
  return q;
}

Component curved(double weight, const Eigen::Vector2d& t, double angle, double c, double b, double s1, double s2) {
  Component k;
  k.type = inklearn::AxisType::kCurved;
  k.weight = weight;
  k.translation = t;
  k.rotation = rotation(angle);
  k.curvature = c;
  k.offset = b;
  k.sigma1 = s1;
  k.sigma2 = s2;
  k.mean = t + k.rotation.transpose() * Eigen::Vector2d(0.0, b);
  k.covariance = k.rotation.transpose() * Eigen::Vector2d(s1, s2).asDiagonal() * k.rotation;
  return k;
}

Component linear(double weight, const Eigen::Vector2d& mean, double angle, double s1, double s2) {
  const Eigen::Matrix2d q = rotation(angle);
  return Mixture::linear_component(weight, mean, q.transpose() * Eigen::Vector2d(s1, s2).asDiagonal() * q);
}

// A timeline entry per component: interval [start, start + span], L1 at start, direction.
ComponentTimeline timeline(const std::vector<std::array<double, 4>>& rows) {
  ComponentTimeline tl;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& [start, span, origin, direction] = rows[k];
    tl.order.push_back(static_cast<int>(k));
    tl.start.push_back(start);
    tl.span.push_back(span);
    tl.l1_origin.push_back(origin);
    tl.direction.push_back(direction);
    tl.time_mean.push_back(start + 0.5 * span);
    tl.time_var.push_back(span * span / 12.0);
  }
  return tl;
}

Eigen::MatrixXd times(double first, double last, double step) {
  const int n = static_cast<int>(std::round((last - first) / step)) + 1;
  return Eigen::VectorXd::LinSpaced(n, first, last);
}

RegressionResult predict(const inklearn::Regressor& r, const Mixture& spatial, const ComponentTimeline& tl,
                         const Eigen::MatrixXd& t) {
  const Mixture joint = inklearn::joint_time_mixture(spatial, tl);
  RegressionQuery q;
  q.model = &joint;
  q.input_dims = {0};
  q.output_dims = {1, 2};
  q.inputs = t;
  q.timeline = &tl;
  return r.predict(q);
}

double polyline_length(const Eigen::MatrixXd& p) {
  double s = 0.0;
  for (Eigen::Index i = 1; i < p.rows(); ++i) s += (p.row(i) - p.row(i - 1)).norm();
  return s;
}

// Largest step and largest second difference of a trajectory sampled at a constant time step.
std::pair<double, double> roughness(const Eigen::MatrixXd& p) {
  double step = 0.0, bend = 0.0;
  for (Eigen::Index i = 1; i < p.rows(); ++i) step = std::max(step, (p.row(i) - p.row(i - 1)).norm());
  for (Eigen::Index i = 1; i + 1 < p.rows(); ++i)
    bend = std::max(bend, (p.row(i + 1) - 2.0 * p.row(i) + p.row(i - 1)).norm());
  return {step, bend};
}

// Distance of x from a polyline.
double distance_to(const Eigen::MatrixXd& polyline, const Eigen::Vector2d& x) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i + 1 < polyline.rows(); ++i) {
    const Eigen::Vector2d a = polyline.row(i).transpose(), e = polyline.row(i + 1).transpose() - a;
    const double w = std::clamp((x - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + w * e - x).norm());
  }
  return best;
}

}  // namespace

TEST_CASE("a single CURVED component: the regression traces its parabola axis at unit speed") {
  const Component k = curved(1.0, {100.0, 80.0}, 0.4, 0.02, 1.5, 300.0, 4.0);
  const Mixture m(2, {k});
  for (double direction : {1.0, -1.0}) {
    const ComponentTimeline tl = timeline({{{5.0, 60.0, -30.0 * direction, direction}}});
    const Eigen::MatrixXd t = times(5.0, 65.0, 0.25);
    const RegressionResult r = predict(*make_fgmr(), m, tl, t);
    for (Eigen::Index i = 0; i < t.rows(); ++i) {
      const Eigen::Vector2d y = k.rotation * (r.mean.row(i).transpose() - k.translation);
      CHECK(y[1] == Approx(k.curvature * y[0] * y[0] + k.offset).margin(1e-9));
      CHECK(inklearn::curve::arc_length(k.curvature, y[0]) == Approx(direction * (-30.0 + t(i, 0) - 5.0)).margin(1e-9));
    }
    CHECK(polyline_length(r.mean) == Approx(60.0).epsilon(1e-4));
  }
}

TEST_CASE("a single LINEAR component: a straight line at unit speed, clamped or continued beyond its interval") {
  const Mixture m(2, {linear(1.0, {50.0, 40.0}, -0.7, 200.0, 3.0)});
  const Eigen::Vector2d axis = m[0].rotation.row(0).transpose();
  const ComponentTimeline tl = timeline({{{0.0, 40.0, -20.0, 1.0}}});
  const Eigen::MatrixXd t = times(-10.0, 50.0, 0.5);
  const RegressionResult tangent = predict(*make_fgmr(), m, tl, t);
  const RegressionResult clamped = predict(*make_fgmr({{"extrapolation", "clamp"}}), m, tl, t);
  const RegressionResult along = predict(*make_fgmr({{"extrapolation", "axis"}}), m, tl, t);
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    const Eigen::Vector2d line = m[0].mean + (-20.0 + t(i, 0)) * axis;
    CHECK((tangent.mean.row(i).transpose() - line).norm() < 1e-9);
    CHECK((along.mean.row(i).transpose() - line).norm() < 1e-9);
    const double s = -20.0 + std::clamp(t(i, 0), 0.0, 40.0);
    CHECK((clamped.mean.row(i).transpose() - (m[0].mean + s * axis)).norm() < 1e-9);
  }
}

TEST_CASE("beyond its interval a CURVED axis continues along its end tangent") {
  const Component k = curved(1.0, {100.0, 80.0}, 0.0, 0.05, 0.0, 300.0, 4.0);
  const Mixture m(2, {k});
  const ComponentTimeline tl = timeline({{{0.0, 20.0, -10.0, 1.0}}});
  const RegressionResult r = predict(*make_fgmr(), m, tl, times(20.0, 30.0, 1.0));
  const double z = inklearn::curve::abscissa_at_arc_length(k.curvature, 10.0);
  const Eigen::Vector2d end = k.translation + Eigen::Vector2d(z, k.curvature * z * z);
  const Eigen::Vector2d g = Eigen::Vector2d(1.0, 2.0 * k.curvature * z).normalized();
  for (int i = 0; i <= 10; ++i) CHECK((r.mean.row(i).transpose() - (end + i * g)).norm() < 1e-9);
}

TEST_CASE("covariance: sigma1 along the axis tangent and sigma2 across, or sigma2 both ways") {
  const Component k = curved(1.0, {0.0, 0.0}, 0.0, 0.05, 0.0, 300.0, 4.0);
  const Mixture m(2, {k});
  const ComponentTimeline tl = timeline({{{0.0, 40.0, -20.0, 1.0}}});
  const Eigen::MatrixXd t = times(0.0, 40.0, 5.0);
  const RegressionResult axis = predict(*make_fgmr(), m, tl, t);
  const RegressionResult width = predict(*make_fgmr({{"covariance", "width"}}), m, tl, t);
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    const double z = inklearn::curve::abscissa_at_arc_length(k.curvature, -20.0 + t(i, 0));
    const Eigen::Vector2d g = Eigen::Vector2d(1.0, 2.0 * k.curvature * z).normalized();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(Eigen::Matrix2d(axis.covariance[static_cast<std::size_t>(i)]));
    CHECK(es.eigenvalues()[1] == Approx(300.0));
    CHECK(es.eigenvalues()[0] == Approx(4.0));
    CHECK(std::abs(es.eigenvectors().col(1).dot(g)) == Approx(1.0));
    CHECK((width.covariance[static_cast<std::size_t>(i)] - 4.0 * Eigen::MatrixXd::Identity(2, 2)).norm() < 1e-9);
  }
}

TEST_CASE("two overlapping components with offset axes give a smooth, continuous trajectory") {
  // Two straight axes 1.5 px apart along u; their time intervals overlap by 10.
  const Mixture m(2, {linear(0.5, {50.0, 50.0}, 0.0, 300.0, 4.0), linear(0.5, {100.0, 51.5}, 0.0, 300.0, 4.0)});
  const ComponentTimeline tl = timeline({{{0.0, 60.0, -30.0, 1.0}}, {{50.0, 60.0, -30.0, 1.0}}});
  const Eigen::MatrixXd t = times(0.0, 110.0, 0.5);
  for (const char* weights : {"windowed", "interval", "marginal"}) {
    const RegressionResult r = predict(*make_fgmr({{"weights", weights}}), m, tl, t);
    const auto [step, bend] = roughness(r.mean);
    INFO(weights << ": largest step " << step << ", largest second difference " << bend);
    CHECK(step < 0.6);
    CHECK(bend < 0.1);
    CHECK(r.mean(0, 0) == Approx(20.0).margin(0.05));
    CHECK(r.mean(t.rows() - 1, 0) == Approx(130.0).margin(0.05));
    for (Eigen::Index i = 1; i < t.rows(); ++i) CHECK(r.mean(i, 0) > r.mean(i - 1, 0));  // never goes back
  }
  // Interval weights follow each axis exactly outside the overlap.
  const RegressionResult r = predict(*make_fgmr({{"weights", "interval"}, {"blend", 2.0}}), m, tl, t);
  CHECK((r.mean.row(40) - Eigen::RowVector2d(40.0, 50.0)).norm() < 1e-9);    // t = 20
  CHECK((r.mean.row(180) - Eigen::RowVector2d(110.0, 51.5)).norm() < 1e-9);  // t = 90
}

TEST_CASE("fgmr needs a timeline and the joint (t, u, v) mixture") {
  const Mixture m(2, {linear(1.0, {50.0, 40.0}, 0.0, 200.0, 3.0)});
  const ComponentTimeline tl = timeline({{{0.0, 40.0, -20.0, 1.0}}});
  const Mixture joint = inklearn::joint_time_mixture(m, tl);
  const auto fgmr = make_fgmr();
  RegressionQuery q;
  q.model = &joint;
  q.input_dims = {0};
  q.output_dims = {1, 2};
  q.inputs = times(0.0, 40.0, 1.0);
  CHECK_THROWS_WITH(fgmr->predict(q), Catch::Matchers::Contains("no component timeline"));
  CHECK_THROWS_AS(fgmr->predict(q), inklearn::ConfigError);
  q.timeline = &tl;
  CHECK(fgmr->predict(q).mean.rows() == 41);
  q.output_dims = {2, 1};
  CHECK_THROWS_AS(fgmr->predict(q), inklearn::ConfigError);
  q.output_dims = {1, 2};
  // A GMM fitted on (t, u, v) directly: time correlated with space.
  Eigen::Matrix3d s;
  s << 100.0, 90.0, 0.0, 90.0, 100.0, 0.0, 0.0, 0.0, 3.0;
  const Mixture fitted(3, {Mixture::linear_component(1.0, Eigen::Vector3d(20.0, 50.0, 40.0), s)});
  q.model = &fitted;
  CHECK_THROWS_WITH(fgmr->predict(q), Catch::Matchers::Contains("joint_time_mixture"));
  q.model = &joint;
  ComponentTimeline short_tl = tl;
  short_tl.span.clear();
  q.timeline = &short_tl;
  CHECK_THROWS_AS(fgmr->predict(q), inklearn::DataError);
  CHECK_THROWS_AS(make_fgmr({{"weights", "sharp"}}), inklearn::ConfigError);
}

// -------- the whole chain on drawn strokes --------------------------------------------------

namespace {

constexpr double kHalfWidth = 4.0;

// A stroke drawn as the pixels within kHalfWidth of a dense centre polyline, its 9-point median
// and a mixture built by hand along it.
struct DrawnStroke {
  Eigen::MatrixXd centre, pixels, median;
  Mixture mixture;
};

void draw(DrawnStroke& d, const std::function<Eigen::Vector2d(double)>& curve) {
  const int dense = 1200;
  d.centre.resize(dense, 2);
  for (int i = 0; i < dense; ++i) d.centre.row(i) = curve(static_cast<double>(i) / (dense - 1)).transpose();
  d.median.resize(9, 2);
  for (int i = 0; i < 9; ++i) d.median.row(i) = curve(i / 8.0).transpose();
  std::vector<Eigen::Vector2d> px;
  for (int row = 0; row < 200; ++row)
    for (int col = 0; col < 200; ++col)
      if (distance_to(d.centre, Eigen::Vector2d(col, row)) <= kHalfWidth) px.emplace_back(col, row);
  d.pixels.resize(static_cast<Eigen::Index>(px.size()), 2);
  for (std::size_t i = 0; i < px.size(); ++i) d.pixels.row(static_cast<Eigen::Index>(i)) = px[i].transpose();
}

// The upper half circle of radius 60 and `k` CURVED components osculating it, their axes
// shifted alternately by +-offset px across the stroke.
DrawnStroke arc_stroke(int k, double offset) {
  const Eigen::Vector2d centre(100.4, 100.7);
  const double radius = 60.0;
  DrawnStroke d;
  draw(d, [&](double p) {
    return Eigen::Vector2d(centre + radius * Eigen::Vector2d(std::cos(kPi * (1 + p)), std::sin(kPi * (1 + p))));
  });
  std::vector<Component> comps;
  for (int j = 0; j < k; ++j) {
    const double mid = kPi * (1.0 + (j + 0.5) / k), length = kPi * radius / k;
    const double shift = (j % 2 == 0 ? 1.0 : -1.0) * offset;
    comps.push_back(curved(1.0 / k, centre + (radius + shift) * Eigen::Vector2d(std::cos(mid), std::sin(mid)),
                           mid + kPi / 2.0, 0.5 / radius, 0.0, length * length / 12.0, kHalfWidth * kHalfWidth / 3.0));
  }
  d.mixture = Mixture(2, comps);
  return d;
}

// A long horizontal (95 px), a quarter turn of radius 10 and 20 px down, as three components of
// very unequal length: LINEAR, CURVED (osculating the turn), LINEAR.
DrawnStroke turn_stroke() {
  const double straight = 95.0, radius = 10.0, bend = kPi / 2.0 * radius, down = 20.0, total = straight + bend + down;
  const Eigen::Vector2d start(30.3, 60.6), turn_centre = start + Eigen::Vector2d(straight, radius);
  DrawnStroke d;
  draw(d, [&](double p) {
    const double s = p * total;
    if (s <= straight) return Eigen::Vector2d(start + Eigen::Vector2d(s, 0.0));
    if (s <= straight + bend) {
      const double a = -kPi / 2.0 + (s - straight) / radius;
      return Eigen::Vector2d(turn_centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
    return Eigen::Vector2d(turn_centre + Eigen::Vector2d(radius, s - straight - bend));
  });
  const double w2 = kHalfWidth * kHalfWidth / 3.0;
  const Eigen::Vector2d bend_mid = turn_centre + radius * Eigen::Vector2d(std::cos(-kPi / 4.0), std::sin(-kPi / 4.0));
  d.mixture = Mixture(
      2, {linear(straight / total, start + Eigen::Vector2d(straight / 2.0, 0.0), 0.0, straight * straight / 12.0, w2),
          curved(bend / total, bend_mid, kPi / 4.0, 0.5 / radius, 0.0, bend * bend / 12.0, w2),
          linear(down / total, turn_centre + Eigen::Vector2d(radius, down / 2.0), kPi / 2.0, down * down / 12.0, w2)});
  return d;
}

struct ChainResult {
  double max_off_centre = 0.0;                        // largest distance of F(t) from the centre line (interior steps)
  double max_bend = 0.0;                              // largest second difference of F at the query step
  double min_half_width = 1e9, max_half_width = 0.0;  // DA brush half-width sqrt(3 w) across F, interior
};

ChainResult chain(const DrawnStroke& d, const nlohmann::json& params, inklearn::L2Source l2) {
  const inklearn::AxisCoordinates axes = d.mixture.axis_coordinates(d.pixels);
  const inklearn::TimeEncoding te = inklearn::encode_time(d.pixels, d.median, d.mixture, axes);
  const double duration = te.diagnostics.duration;
  const Eigen::MatrixXd t = times(0.0, duration, duration / std::round(2.0 * duration));  // ~0.5 px steps
  const RegressionResult r = predict(*make_fgmr(params), d.mixture, te.timeline, t);
  inklearn::Trajectory tr;
  tr.time = t.col(0);
  tr.position = r.mean;
  tr.covariance.assign(r.covariance.begin(), r.covariance.end());
  inklearn::DeviationOptions o;
  o.l2_source = l2;
  const inklearn::DeviationResult da = inklearn::deviation_analysis(tr, d.pixels, te.time, axes.l2, o);
  ChainResult out;
  out.max_bend = roughness(r.mean).second;
  for (Eigen::Index i = 1; i + 1 < t.rows(); ++i) {
    if (t(i, 0) < 3.0 * kHalfWidth || t(i, 0) > duration - 3.0 * kHalfWidth) continue;
    out.max_off_centre = std::max(out.max_off_centre, distance_to(d.centre, r.mean.row(i).transpose()));
    const Eigen::Vector2d g = (r.mean.row(i + 1) - r.mean.row(i - 1)).normalized().transpose(), n(-g[1], g[0]);
    const double hw = std::sqrt(3.0 * n.dot(da.trajectory.covariance[static_cast<std::size_t>(i)] * n));
    out.min_half_width = std::min(out.min_half_width, hw);
    out.max_half_width = std::max(out.max_half_width, hw);
  }
  return out;
}

}  // namespace

TEST_CASE("time encoding -> fgmr -> deviation analysis on drawn strokes") {
  SECTION("an arc whose component axes are offset by +-1 px") {
    const ChainResult c = chain(arc_stroke(5, 1.0), nlohmann::json::object(), inklearn::L2Source::kTrajectory);
    INFO("off centre " << c.max_off_centre << " px, bend " << c.max_bend << ", half-width in [" << c.min_half_width
                       << ", " << c.max_half_width << "]");
    CHECK(c.max_off_centre < 1.1);
    CHECK(c.max_bend < 0.05);
    // The brush is centred on F, so where F is off the centre line it must be wider by that much.
    CHECK(c.min_half_width > 0.9 * kHalfWidth);
    CHECK(c.max_half_width < 1.1 * kHalfWidth + c.max_off_centre);
  }
  SECTION("a long straight, a tight turn and a short leg") {
    const ChainResult c = chain(turn_stroke(), nlohmann::json::object(), inklearn::L2Source::kTrajectory);
    INFO("off centre " << c.max_off_centre << " px, bend " << c.max_bend << ", half-width in [" << c.min_half_width
                       << ", " << c.max_half_width << "]");
    CHECK(c.max_off_centre < 0.5);
    CHECK(c.max_bend < 0.1);
    // Along the horizontal, 0.6 px above and below the centre line, the farthest pixel centres
    // inside the drawn band are 3.6 px away: the max statistic sees 3.6, not 4.
    CHECK(c.min_half_width > 0.85 * kHalfWidth);
    CHECK(c.max_half_width < 1.1 * kHalfWidth + c.max_off_centre);
  }
}

// Not run by default (`fgmr_tests "[.report]" -r compact`): the figures quoted in
// docs/time-and-deviation.md for the weight and extrapolation options and the DA L2 sources.
TEST_CASE("report: fgmr options and DA L2 source on drawn strokes", "[.report]") {
  const std::vector<std::pair<std::string, DrawnStroke>> strokes = {{"arc, axes +-0", arc_stroke(5, 0.0)},
                                                                    {"arc, axes +-1", arc_stroke(5, 1.0)},
                                                                    {"arc, axes +-2", arc_stroke(5, 2.0)},
                                                                    {"turn", turn_stroke()}};
  const std::vector<nlohmann::json> variants = {nlohmann::json::object(),
                                                {{"blend", 2.0}},
                                                {{"weights", "interval"}, {"blend", 2.0}},
                                                {{"weights", "marginal"}},
                                                {{"weights", "marginal"}, {"extrapolation", "clamp"}},
                                                {{"weights", "marginal"}, {"extrapolation", "axis"}},
                                                {{"extrapolation", "clamp"}}};
  for (const auto& [name, stroke] : strokes)
    for (const auto& params : variants)
      for (const auto l2 : {inklearn::L2Source::kTrajectory, inklearn::L2Source::kComponent}) {
        const ChainResult c = chain(stroke, params, l2);
        WARN(name << " | " << params.dump() << " | L2 to "
                  << (l2 == inklearn::L2Source::kTrajectory ? "trajectory" : "component") << " | off centre "
                  << c.max_off_centre << " px | max 2nd difference " << c.max_bend << " px | DA half-width ["
                  << c.min_half_width << ", " << c.max_half_width << "] (drawn " << kHalfWidth << ")");
        CHECK(c.max_half_width > 0.0);
      }
}
