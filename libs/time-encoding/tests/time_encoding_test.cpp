// Tests of time encoding (core/time_encoding.hpp) on synthetic strokes: a known centre curve drawn
// with a known half-width as a set of pixels, and mixtures built by hand along it (LINEAR chunks
// and CURVED parabola pieces), so no mixture plugin is involved. The truth is the arc length of
// each pixel's foot point on the dense centre curve.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/mixture.hpp"
#include "inklearn/time_encoding/time_encoding.hpp"

using inklearn::AxisCoordinates;
using inklearn::Component;
using inklearn::Mixture;
using inklearn::TimeEncoding;
using inklearn::TimeEncodingOptions;

namespace {

constexpr double kPi = 3.14159265358979323846;

using CurveFn = std::function<Eigen::Vector2d(double)>;  // parameter in [0, 1]

// A curve drawn as pixels: every integer (u, v) within `half_width` of the dense centre polyline.
struct Drawn {
  Eigen::MatrixXd centre;    // dense polyline
  Eigen::VectorXd centre_s;  // its cumulative arc length
  Eigen::MatrixXd pixels;    // N x 2
  Eigen::VectorXd s_true;    // arc length of each pixel's foot point
  double length = 0.0;
};

Drawn draw(const CurveFn& curve, double half_width, int dense = 1500) {
  Drawn d;
  d.centre.resize(dense, 2);
  d.centre_s.resize(dense);
  for (int i = 0; i < dense; ++i) d.centre.row(i) = curve(static_cast<double>(i) / (dense - 1)).transpose();
  d.centre_s[0] = 0.0;
  for (int i = 1; i < dense; ++i) d.centre_s[i] = d.centre_s[i - 1] + (d.centre.row(i) - d.centre.row(i - 1)).norm();
  d.length = d.centre_s[dense - 1];
  const Eigen::Vector2d lo = d.centre.colwise().minCoeff().transpose().array() - half_width - 1.0;
  const Eigen::Vector2d hi = d.centre.colwise().maxCoeff().transpose().array() + half_width + 1.0;
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> feet;
  for (int v = static_cast<int>(std::floor(lo[1])); v <= static_cast<int>(std::ceil(hi[1])); ++v)
    for (int u = static_cast<int>(std::floor(lo[0])); u <= static_cast<int>(std::ceil(hi[0])); ++u) {
      const Eigen::Vector2d x(u, v);
      double best = std::numeric_limits<double>::infinity(), foot = 0.0;
      for (int i = 0; i + 1 < dense; ++i) {
        const Eigen::Vector2d a = d.centre.row(i).transpose(), e = d.centre.row(i + 1).transpose() - a;
        const double w = std::clamp((x - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
        const double dist = (a + w * e - x).norm();
        if (dist < best) best = dist, foot = d.centre_s[i] + w * e.norm();
      }
      if (best <= half_width) pts.push_back(x), feet.push_back(foot);
    }
  d.pixels.resize(static_cast<Eigen::Index>(pts.size()), 2);
  d.s_true.resize(static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    d.pixels.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
    d.s_true[static_cast<Eigen::Index>(i)] = feet[i];
  }
  return d;
}

// A coarse median (the prior trajectory) with `points` vertices on the curve.
Eigen::MatrixXd coarse_median(const CurveFn& curve, int points) {
  Eigen::MatrixXd m(points, 2);
  for (int i = 0; i < points; ++i) m.row(i) = curve(static_cast<double>(i) / (points - 1)).transpose();
  return m;
}

CurveFn arc() {  // half circle of radius 60, counter-clockwise in (u, v)
  return [](double p) {
    return Eigen::Vector2d(100.0 + 60.0 * std::cos(kPi * (1.0 + p)), 100.0 + 60.0 * std::sin(kPi * (1.0 + p)));
  };
}
CurveFn s_curve() {  // one period of a sine, amplitude 25
  return [](double p) { return Eigen::Vector2d(20.0 + 160.0 * p, 100.0 + 25.0 * std::sin(2.0 * kPi * p)); };
}
CurveFn hook() {  // 70 px down, a 135-degree turn of radius 8, then 14 px up-left (a vertical hook)
  return [](double p) {
    const double down = 70.0, radius = 8.0, turn = 0.75 * kPi, bend = radius * turn, back = 14.0;
    const double s = p * (down + bend + back);
    if (s <= down) return Eigen::Vector2d(50.0, 20.0 + s);
    const Eigen::Vector2d centre(50.0 - radius, 20.0 + down);
    if (s <= down + bend) {
      const double a = (s - down) / radius;  // from angle 0 (pointing +u) turning towards +v
      return Eigen::Vector2d(centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
    const Eigen::Vector2d end = centre + radius * Eigen::Vector2d(std::cos(turn), std::sin(turn));
    const Eigen::Vector2d dir(-std::sin(turn), std::cos(turn));
    return Eigen::Vector2d(end + (s - down - bend) * dir);
  };
}

// Indices of the pixels whose true arc length falls in each of k equal chunks.
std::vector<std::vector<Eigen::Index>> chunks(const Drawn& d, int k) {
  std::vector<std::vector<Eigen::Index>> out(static_cast<std::size_t>(k));
  for (Eigen::Index n = 0; n < d.pixels.rows(); ++n)
    out[static_cast<std::size_t>(std::min(k - 1, static_cast<int>(d.s_true[n] / d.length * k)))].push_back(n);
  return out;
}

// k LINEAR components: the mean and covariance of each chunk of pixels.
Mixture linear_mixture(const Drawn& d, int k) {
  std::vector<Component> comps;
  for (const auto& idx : chunks(d, k)) {
    Eigen::MatrixXd x(static_cast<Eigen::Index>(idx.size()), 2);
    for (std::size_t i = 0; i < idx.size(); ++i) x.row(static_cast<Eigen::Index>(i)) = d.pixels.row(idx[i]);
    const Eigen::Vector2d mean = x.colwise().mean().transpose();
    const Eigen::MatrixXd c = x.rowwise() - mean.transpose();
    comps.push_back(Mixture::linear_component(static_cast<double>(idx.size()) / static_cast<double>(d.pixels.rows()),
                                              mean, c.transpose() * c / static_cast<double>(idx.size())));
  }
  return Mixture(2, comps);
}

// k CURVED components: a parabola osculating the centre curve at the middle of each chunk.
Mixture curved_mixture(const Drawn& d, int k, double half_width) {
  std::vector<Component> comps;
  const auto parts = chunks(d, k);
  const Eigen::Index dense = d.centre.rows();
  for (int j = 0; j < k; ++j) {
    const double s_mid = (j + 0.5) * d.length / k;
    Eigen::Index i = 1;
    while (i + 2 < dense && d.centre_s[i] < s_mid) ++i;
    auto angle = [&](Eigen::Index a) {
      const Eigen::Vector2d e = d.centre.row(a + 1) - d.centre.row(a);
      return std::atan2(e[1], e[0]);
    };
    double turn = angle(i) - angle(i - 1);
    turn = std::remainder(turn, 2.0 * kPi);
    const double kappa = turn / (0.5 * (d.centre_s[i + 1] - d.centre_s[i - 1]));
    const Eigen::Vector2d tangent = (d.centre.row(i + 1) - d.centre.row(i - 1)).normalized().transpose();
    Component c;
    c.type = inklearn::AxisType::kCurved;
    c.weight = static_cast<double>(parts[static_cast<std::size_t>(j)].size()) / static_cast<double>(d.pixels.rows());
    c.translation = d.centre.row(i).transpose();
    c.rotation << tangent[0], tangent[1], -tangent[1], tangent[0];
    c.curvature = 0.5 * kappa;
    c.offset = 0.0;
    c.sigma1 = std::pow(d.length / k, 2) / 12.0;
    c.sigma2 = half_width * half_width / 3.0;
    c.mean = c.translation;
    c.covariance = c.rotation.transpose() * Eigen::Vector2d(c.sigma1, c.sigma2).asDiagonal() * c.rotation;
    comps.push_back(c);
  }
  return Mixture(2, comps);
}

// How well t follows the true arc length s on [lo, hi] (the round caps excluded): least-squares
// t = a + b s, the largest distance of the 2-px bin means of t from that line, and whether the
// bin means increase strictly.
struct Linearity {
  double slope = 0.0;
  double max_residual = 0.0;
  bool monotone = true;
};

Linearity linearity(const Eigen::VectorXd& t, const Eigen::VectorXd& s, double lo, double hi) {
  double n = 0, ms = 0, mt = 0, sst = 0, sss = 0;
  for (Eigen::Index i = 0; i < t.size(); ++i)
    if (s[i] >= lo && s[i] <= hi) n += 1, ms += s[i], mt += t[i];
  ms /= n;
  mt /= n;
  for (Eigen::Index i = 0; i < t.size(); ++i)
    if (s[i] >= lo && s[i] <= hi) sst += (s[i] - ms) * (t[i] - mt), sss += (s[i] - ms) * (s[i] - ms);
  Linearity out;
  out.slope = sst / sss;
  const int bins = static_cast<int>((hi - lo) / 2.0);
  double previous = -std::numeric_limits<double>::infinity();
  for (int b = 0; b < bins; ++b) {
    double sum_t = 0, sum_s = 0, count = 0;
    for (Eigen::Index i = 0; i < t.size(); ++i)
      if (s[i] >= lo + 2.0 * b && s[i] < lo + 2.0 * (b + 1)) sum_t += t[i], sum_s += s[i], count += 1;
    if (count == 0) continue;
    const double bin_t = sum_t / count, bin_s = sum_s / count;
    out.max_residual = std::max(out.max_residual, std::abs(bin_t - (mt + out.slope * (bin_s - ms))));
    out.monotone = out.monotone && bin_t > previous;
    previous = bin_t;
  }
  return out;
}

struct Case {
  const char* name;
  CurveFn curve;
  bool curved;
  int components;
};

TimeEncoding encode(const Drawn& d, const Eigen::MatrixXd& median, const Mixture& m,
                    const TimeEncodingOptions& o = {}) {
  return inklearn::encode_time(d.pixels, median, m, m.axis_coordinates(d.pixels), o);
}

// Time encoding of labelled points (each in its own LINEAR component, fitted to its points)
// against a median, all rotated by `angle` and shifted off the integer grid.
TimeEncoding encode_rotated(const std::vector<Eigen::Vector2d>& base, const std::vector<int>& label,
                            const std::vector<Eigen::Vector2d>& median_base, double angle) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  const Eigen::Vector2d shift(100.3, 97.1);
  const auto n = static_cast<Eigen::Index>(base.size());
  Eigen::MatrixXd samples(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) samples.row(i) = (r * base[static_cast<std::size_t>(i)] + shift).transpose();
  Eigen::MatrixXd median(static_cast<Eigen::Index>(median_base.size()), 2);
  for (std::size_t i = 0; i < median_base.size(); ++i)
    median.row(static_cast<Eigen::Index>(i)) = (r * median_base[i] + shift).transpose();
  const int k_count = *std::max_element(label.begin(), label.end()) + 1;
  std::vector<Component> comps;
  for (int k = 0; k < k_count; ++k) {
    std::vector<Eigen::Index> idx;
    for (Eigen::Index i = 0; i < n; ++i)
      if (label[static_cast<std::size_t>(i)] == k) idx.push_back(i);
    Eigen::MatrixXd x(static_cast<Eigen::Index>(idx.size()), 2);
    for (std::size_t i = 0; i < idx.size(); ++i) x.row(static_cast<Eigen::Index>(i)) = samples.row(idx[i]);
    const Eigen::Vector2d mean = x.colwise().mean().transpose();
    const Eigen::MatrixXd c = x.rowwise() - mean.transpose();
    comps.push_back(
        Mixture::linear_component(1.0 / k_count, mean, c.transpose() * c / static_cast<double>(idx.size())));
  }
  const Mixture m(2, comps);
  AxisCoordinates axes = m.axis_coordinates(samples);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int k = label[static_cast<std::size_t>(i)];
    Component alone = m[k];
    alone.weight = 1.0;
    axes.component[i] = k;
    axes.l1[i] = Mixture(2, {alone}).axis_coordinates(samples.row(i)).l1[0];
  }
  return inklearn::encode_time(samples, median, m, axes);
}

// Correlation of the time of component k's samples with coordinate `axis` of their unrotated points.
double time_correlation(const TimeEncoding& te, const std::vector<Eigen::Vector2d>& base, const std::vector<int>& label,
                        int k, int axis) {
  double st = 0, sx = 0, stt = 0, sxx = 0, stx = 0, count = 0;
  for (std::size_t i = 0; i < base.size(); ++i)
    if (label[i] == k) {
      const double t = te.time[static_cast<Eigen::Index>(i)], x = base[i][axis];
      st += t, sx += x, stt += t * t, sxx += x * x, stx += t * x, count += 1;
    }
  return (stx - st * sx / count) / std::sqrt((stt - st * st / count) * (sxx - sx * sx / count));
}

}  // namespace

TEST_CASE("time is monotone along the curve and proportional to arc length within 2 %") {
  const double half_width = 4.0;
  const Case cases[] = {{"arc, 6 linear", arc(), false, 6},   {"arc, 3 curved", arc(), true, 3},
                        {"S, 8 linear", s_curve(), false, 8}, {"S, 4 curved", s_curve(), true, 4},
                        {"hook, 8 linear", hook(), false, 8}, {"hook, 6 curved", hook(), true, 6}};
  for (const Case& c : cases) {
    const Drawn d = draw(c.curve, half_width);
    const Mixture m = c.curved ? curved_mixture(d, c.components, half_width) : linear_mixture(d, c.components);
    const TimeEncoding te = encode(d, coarse_median(c.curve, 9), m);
    const Linearity lin = linearity(te.time, d.s_true, half_width, d.length - half_width);
    INFO(c.name << ": slope " << lin.slope << ", max residual " << lin.max_residual << " px of " << d.length);
    CHECK(lin.monotone);
    CHECK(std::abs(lin.slope - 1.0) < 0.02);
    CHECK(lin.max_residual < 0.02 * d.length);
    CHECK(te.time.minCoeff() == 0.0);
    CHECK(static_cast<int>(te.timeline.order.size()) == c.components);
    for (double jump : te.diagnostics.border_jump) CHECK(jump == Approx(0.0).margin(1e-9));
  }
}

TEST_CASE("L1 = l1_origin + direction (t - start) holds per sample, with and without normalisation") {
  const Drawn d = draw(s_curve(), 4.0);
  const Mixture m = curved_mixture(d, 4, 4.0);
  const AxisCoordinates axes = m.axis_coordinates(d.pixels);
  for (double duration : {0.0, 10.0}) {
    TimeEncodingOptions o;
    o.duration = duration;
    const TimeEncoding te = inklearn::encode_time(d.pixels, coarse_median(s_curve(), 9), m, axes, o);
    const auto& tl = te.timeline;
    double worst = 0.0;
    for (Eigen::Index n = 0; n < d.pixels.rows(); ++n) {
      const auto k = static_cast<std::size_t>(axes.component[n]);
      worst = std::max(worst, std::abs(axes.l1[n] - (tl.l1_origin[k] + tl.direction[k] * (te.time[n] - tl.start[k]))));
      CHECK(te.time[n] >= tl.start[k] - 1e-9);
      CHECK(te.time[n] <= tl.start[k] + tl.span[k] + 1e-9);
    }
    CHECK(worst < 1e-9);
    if (duration > 0.0) CHECK(te.time.maxCoeff() == Approx(duration));
    for (int k : tl.order) {
      CHECK(tl.time_var[static_cast<std::size_t>(k)] > 0.0);
      CHECK(tl.time_mean[static_cast<std::size_t>(k)] >= tl.start[static_cast<std::size_t>(k)]);
    }
  }
}

TEST_CASE("reversing the median reverses time") {
  const Drawn d = draw(arc(), 4.0);
  const Mixture m = linear_mixture(d, 6);
  const Eigen::MatrixXd median = coarse_median(arc(), 9);
  const TimeEncoding te = encode(d, median.colwise().reverse(), m);
  const Linearity lin = linearity(te.time, Eigen::VectorXd(d.length - d.s_true.array()), 4.0, d.length - 4.0);
  CHECK(lin.monotone);
  CHECK(std::abs(lin.slope - 1.0) < 0.02);
  CHECK(te.timeline.order.front() == 5);
}

TEST_CASE("cumulative offsets overshoot where the literal options leave jumps, continuous does not") {
  // On an arc, the argmax cells of linear chunks have radial borders: the outer edge is longer
  // than the centre line, so max - min L1 per component exceeds its share of the arc length.
  const Drawn d = draw(arc(), 4.0);
  const Mixture m = linear_mixture(d, 6);
  const Eigen::MatrixXd median = coarse_median(arc(), 9);
  TimeEncodingOptions cumulative;
  cumulative.offsets = inklearn::TimeOffsets::kCumulative;
  const TimeEncoding cont = encode(d, median, m), cum = encode(d, median, m, cumulative);
  CHECK(cum.diagnostics.duration > cont.diagnostics.duration + 2.0);
  for (double jump : cum.diagnostics.border_jump) CHECK(jump < -0.3);  // time jumps forward at each border
  CHECK(linearity(cum.time, d.s_true, 4.0, d.length - 4.0).slope > 1.02);
}

TEST_CASE("paper offsets start component k at max L1 of component k-1") {
  const Drawn d = draw(s_curve(), 4.0);
  const Mixture m = linear_mixture(d, 4);
  const AxisCoordinates axes = m.axis_coordinates(d.pixels);
  TimeEncodingOptions paper;
  paper.offsets = inklearn::TimeOffsets::kPaper;
  const TimeEncoding te = inklearn::encode_time(d.pixels, coarse_median(s_curve(), 9), m, axes, paper);
  const auto& tl = te.timeline;
  // Undo the final shift with component order[0], which starts at 0 before it.
  const double shift = -tl.start[static_cast<std::size_t>(tl.order[0])];
  for (std::size_t i = 1; i < tl.order.size(); ++i) {
    const auto prev = static_cast<std::size_t>(tl.order[i - 1]);
    double max_l1 = -std::numeric_limits<double>::infinity();
    for (Eigen::Index n = 0; n < axes.l1.size(); ++n)
      if (static_cast<std::size_t>(axes.component[n]) == prev)
        max_l1 = std::max(max_l1, tl.direction[prev] * axes.l1[n]);
    CHECK(tl.start[static_cast<std::size_t>(tl.order[i])] + shift == Approx(max_l1).margin(1e-9));
  }
}

TEST_CASE("median ordering handles a hook; principal-direction ordering does not") {
  const Drawn d = draw(hook(), 4.0);
  const Mixture m = linear_mixture(d, 8);
  const Eigen::MatrixXd median = coarse_median(hook(), 12);
  TimeEncodingOptions principal;
  principal.ordering = inklearn::ComponentOrdering::kPrincipal;
  const Linearity good = linearity(encode(d, median, m).time, d.s_true, 4.0, d.length - 4.0);
  const Linearity bad = linearity(encode(d, median, m, principal).time, d.s_true, 4.0, d.length - 4.0);
  CHECK(good.monotone);
  CHECK(std::abs(good.slope - 1.0) < 0.02);
  CHECK_FALSE(bad.monotone);
}

TEST_CASE("a component beyond a corner of the median runs on with the stroke, whatever the rounding") {
  // An L-shaped stroke: right along the median's first segment, then down along its second, with
  // a shoulder of ink above the corner (u > 40, v < 0), where the pen overshoots before it turns
  // down. Every sample of the shoulder has the corner itself as its foot on the median, so their
  // median arc lengths are all equal and say nothing about the direction of the component that
  // holds them. The pen leaves the shoulder going down: its clock must run down (towards the
  // median after the corner; its axis is vertical). Rotating the whole stroke by different angles
  // changes only the rounding of those equal arc lengths (the code before this rule ran 7 of
  // these 17 up).
  std::vector<Eigen::Vector2d> base;
  std::vector<int> label;
  for (int u = 0; u <= 39; ++u)
    for (int v = -5; v <= 5; ++v) base.emplace_back(u, v), label.push_back(0);
  for (int u = 35; u <= 45; ++u)
    for (int v = 6; v <= 40; ++v) base.emplace_back(u, v), label.push_back(1);
  for (int u = 41; u <= 46; ++u)
    for (int v = -12; v <= -1; ++v) base.emplace_back(u, v), label.push_back(2);
  const std::vector<Eigen::Vector2d> median = {{0.0, 0.0}, {40.0, 0.0}, {40.0, 40.0}};
  int runs_down = 0, angles = 0;
  for (double angle = 0.1; angle < 2.0 * kPi; angle += 0.37, ++angles) {
    const TimeEncoding te = encode_rotated(base, label, median, angle);
    REQUIRE(te.timeline.order == std::vector<int>{0, 2, 1});
    const double corr = time_correlation(te, base, label, 2, 1);
    INFO("angle " << angle << ": correlation of the shoulder's time with v " << corr);
    CHECK(corr > 0.99);
    runs_down += corr > 0.99;
  }
  CHECK(runs_down == angles);
}

TEST_CASE("caps beyond the ends of the median run from the start and to the end") {
  // A straight stroke with a cap of ink before the median's first point and one after its last:
  // every sample of a cap has that end point as its foot. The pen comes out of the first cap
  // towards the median and goes into the last one away from it, so both caps' clocks run with u.
  std::vector<Eigen::Vector2d> base;
  std::vector<int> label;
  for (int u = -10; u <= 50; ++u)
    for (int v = -2; v <= 2; ++v) base.emplace_back(u, v), label.push_back(u < 0 ? 0 : u > 40 ? 2 : 1);
  const std::vector<Eigen::Vector2d> median = {{0.0, 0.0}, {40.0, 0.0}};
  for (double angle = 0.1; angle < 2.0 * kPi; angle += 0.53) {
    const TimeEncoding te = encode_rotated(base, label, median, angle);
    REQUIRE(te.timeline.order == std::vector<int>{0, 1, 2});
    INFO("angle " << angle);
    CHECK(time_correlation(te, base, label, 0, 0) > 0.99);
    CHECK(time_correlation(te, base, label, 1, 0) > 0.99);
    CHECK(time_correlation(te, base, label, 2, 0) > 0.99);
  }
}

TEST_CASE("components without samples are left out of the order") {
  const Drawn d = draw(arc(), 4.0);
  Mixture m = linear_mixture(d, 3);
  AxisCoordinates axes = m.axis_coordinates(d.pixels);
  for (Eigen::Index n = 0; n < axes.component.size(); ++n)
    if (axes.component[n] == 1) axes.component[n] = 0;  // nobody in component 1
  const TimeEncoding te = inklearn::encode_time(d.pixels, coarse_median(arc(), 9), m, axes);
  CHECK(te.timeline.order == std::vector<int>{0, 2});
  CHECK(te.diagnostics.empty_components == 1);
  CHECK(te.diagnostics.samples_per_component[1] == 0);
  CHECK(te.timeline.time_var[1] == 0.25);
  const Mixture joint = inklearn::joint_time_mixture(m, te.timeline);
  joint.validate();
  CHECK(joint.dim() == 3);
  CHECK(joint[1].weight == 0.0);
  CHECK(joint[0].weight + joint[2].weight == Approx(1.0));
  CHECK(joint[2].mean[0] == Approx(te.timeline.time_mean[2]));
  CHECK(joint[2].covariance(0, 0) == Approx(te.timeline.time_var[2]));
  CHECK(joint[2].covariance(0, 1) == 0.0);
  CHECK((joint[2].rotation - m[2].rotation).norm() == 0.0);
}

TEST_CASE("joint time mixture keeps the curved axis of each component") {
  const Drawn d = draw(arc(), 4.0);
  const Mixture m = curved_mixture(d, 3, 4.0);
  const TimeEncoding te = encode(d, coarse_median(arc(), 9), m);
  const Mixture joint = inklearn::joint_time_mixture(m, te.timeline);
  joint.validate();
  for (int k = 0; k < 3; ++k) {
    CHECK(joint[k].curvature == m[k].curvature);
    CHECK(joint[k].translation == m[k].translation);
    CHECK(joint[k].sigma1 == m[k].sigma1);
    CHECK((joint[k].covariance.bottomRightCorner(2, 2) - m[k].covariance).norm() < 1e-9);
  }
}

TEST_CASE("time encoding rejects inconsistent input") {
  const Drawn d = draw(arc(), 3.0);
  const Mixture m = linear_mixture(d, 2);
  const AxisCoordinates axes = m.axis_coordinates(d.pixels);
  const Eigen::MatrixXd median = coarse_median(arc(), 5);
  CHECK_THROWS_AS(inklearn::encode_time(d.pixels.topRows(3), median, m, axes), inklearn::DataError);
  CHECK_THROWS_AS(inklearn::encode_time(d.pixels, median.topRows(1), m, axes), inklearn::DataError);
  AxisCoordinates bad = axes;
  bad.component[0] = 7;
  CHECK_THROWS_AS(inklearn::encode_time(d.pixels, median, m, bad), inklearn::DataError);
  const Mixture joint3(3, {Mixture::linear_component(1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity())});
  CHECK_THROWS_AS(inklearn::encode_time(d.pixels, median, joint3, axes), inklearn::DataError);
  inklearn::ComponentTimeline empty;
  CHECK_THROWS_AS(inklearn::joint_time_mixture(m, empty), inklearn::DataError);
}

TEST_CASE("a one-pixel stroke with a zero-length median encodes to t = 0") {
  const Eigen::MatrixXd pixel = (Eigen::MatrixXd(1, 2) << 10.0, 20.0).finished();
  const Eigen::MatrixXd median = (Eigen::MatrixXd(2, 2) << 10.0, 20.0, 10.0, 20.0).finished();
  const Mixture m(2, {Mixture::linear_component(1.0, Eigen::Vector2d(10.0, 20.0), Eigen::Matrix2d::Identity())});
  TimeEncodingOptions o;
  o.duration = 5.0;
  const TimeEncoding te = inklearn::encode_time(pixel, median, m, m.axis_coordinates(pixel), o);
  CHECK(te.time[0] == 0.0);
  CHECK(te.timeline.order == std::vector<int>{0});
  CHECK(te.timeline.span[0] == 0.0);
  CHECK(te.timeline.time_var[0] == 0.25);
  CHECK(te.diagnostics.median_length == 0.0);
}

TEST_CASE("time encoding options from JSON") {
  const auto o = TimeEncodingOptions::from_json(
      {{"ordering", "principal"}, {"time_offsets", "paper"}, {"duration", 2.5}, {"min_time_var", 1.0}});
  CHECK(o.ordering == inklearn::ComponentOrdering::kPrincipal);
  CHECK(o.offsets == inklearn::TimeOffsets::kPaper);
  CHECK(o.duration == 2.5);
  CHECK(o.min_time_var == 1.0);
  CHECK(TimeEncodingOptions::from_json(nullptr).offsets == inklearn::TimeOffsets::kContinuous);
  CHECK_THROWS_AS(TimeEncodingOptions::from_json({{"time_offset", "paper"}}), inklearn::ConfigError);
  CHECK_THROWS_AS(TimeEncodingOptions::from_json({{"time_offsets", "linear"}}), inklearn::ConfigError);
  CHECK_THROWS_AS(TimeEncodingOptions::from_json({{"duration", -1}}), inklearn::ConfigError);
}

// Not run by default (`core_tests "[.report]" -s`): prints the linearity figures quoted in
// docs/time-and-deviation.md for every offset option, and checks that the default is the best.
TEST_CASE("report: time-encoding linearity per offset option", "[.report]") {
  const Case cases[] = {{"arc, 6 linear", arc(), false, 6},   {"arc, 3 curved", arc(), true, 3},
                        {"S, 8 linear", s_curve(), false, 8}, {"S, 4 curved", s_curve(), true, 4},
                        {"hook, 8 linear", hook(), false, 8}, {"hook, 6 curved", hook(), true, 6}};
  const std::pair<const char*, inklearn::TimeOffsets> modes[] = {{"continuous", inklearn::TimeOffsets::kContinuous},
                                                                 {"cumulative", inklearn::TimeOffsets::kCumulative},
                                                                 {"paper", inklearn::TimeOffsets::kPaper}};
  for (const Case& c : cases) {
    const Drawn d = draw(c.curve, 4.0);
    const Mixture m = c.curved ? curved_mixture(d, c.components, 4.0) : linear_mixture(d, c.components);
    double best_error = std::numeric_limits<double>::infinity();
    std::string best;
    for (const auto& [name, mode] : modes) {
      TimeEncodingOptions o;
      o.offsets = mode;
      const TimeEncoding te = encode(d, coarse_median(c.curve, 9), m, o);
      const Linearity lin = linearity(te.time, d.s_true, 4.0, d.length - 4.0);
      WARN(c.name << " [" << name << "]: slope " << lin.slope << ", max bin residual "
                  << 100.0 * lin.max_residual / d.length << " % of L = " << d.length << ", duration / L "
                  << te.diagnostics.duration / d.length << ", monotone " << lin.monotone);
      const double error = std::abs(lin.slope - 1.0) + lin.max_residual / d.length;
      if (error < best_error) best_error = error, best = name;
    }
    CHECK(best == "continuous");
  }
}
