// Geometry of the curved-axis EM engine (method.md §2.3, §2.4): weighted moments, the principal
// frame, the parabola fit, projections onto a parabola with their arc lengths and distances, and
// the second moments about a curve.
#include <algorithm>
#include <cmath>

#include "detail.hpp"

namespace inklearn::curved {

using namespace detail;

WeightedMoments weighted_moments(const Eigen::Ref<const Eigen::MatrixXd>& X,
                                 const Eigen::Ref<const Eigen::VectorXd>& w) {
  WeightedMoments m;
  double sx = 0, sy = 0;
  for (Eigen::Index n = 0; n < X.rows(); ++n) {
    m.total += w[n];
    sx += w[n] * X(n, 0);
    sy += w[n] * X(n, 1);
  }
  if (!(m.total > 0.0)) return m;
  m.mean = Eigen::Vector2d(sx / m.total, sy / m.total);
  double cxx = 0, cxy = 0, cyy = 0;
  for (Eigen::Index n = 0; n < X.rows(); ++n) {
    const double dx = X(n, 0) - m.mean[0], dy = X(n, 1) - m.mean[1];
    cxx += w[n] * dx * dx;
    cxy += w[n] * dx * dy;
    cyy += w[n] * dy * dy;
  }
  m.covariance << cxx / m.total, cxy / m.total, cxy / m.total, cyy / m.total;
  return m;
}

Frame principal_frame(const Eigen::Matrix2d& covariance, const Eigen::Vector2d* previous) {
  // Closed-form symmetric 2x2 eigen-decomposition (stable for equal eigenvalues).
  const double a = covariance(0, 0), b = 0.5 * (covariance(0, 1) + covariance(1, 0)), d = covariance(1, 1);
  const double half_trace = 0.5 * (a + d), r = std::hypot(0.5 * (a - d), b);
  Frame f;
  f.lambda_major = half_trace + r;
  f.lambda_minor = half_trace - r;
  Eigen::Vector2d major;
  if (r == 0.0) {
    major = Eigen::Vector2d(1.0, 0.0);
  } else {
    const double angle = 0.5 * std::atan2(2.0 * b, a - d);
    major = Eigen::Vector2d(std::cos(angle), std::sin(angle));
  }
  const bool flip = previous != nullptr ? major.dot(*previous) < 0.0
                                        : (std::abs(major[0]) >= std::abs(major[1]) ? major[0] < 0.0 : major[1] < 0.0);
  if (flip) major = -major;
  f.rotation << major[0], major[1], -major[1], major[0];
  return f;
}

Parabola fit_parabola(const Eigen::Ref<const Eigen::VectorXd>& y1, const Eigen::Ref<const Eigen::VectorXd>& y2,
                      const Eigen::Ref<const Eigen::VectorXd>& w) {
  ParabolaSums sums;
  for (Eigen::Index n = 0; n < y1.size(); ++n) sums.add(y1[n], y2[n], w[n]);
  return sums.solve();
}

RootSet project_roots(double c, double b, double y1, double y2, curve::ProjectionRule rule) {
  const curve::Projection p = curve::project(c, b, y1, y2, rule);
  RootSet r;
  r.count = p.count;
  for (int j = 0; j < p.count; ++j) {
    const auto u = static_cast<std::size_t>(j);
    r.z[u] = p.z[u];
    r.l1[u] = curve::arc_length(c, p.z[u]);
    r.l2[u] = p.distance[u];
  }
  return r;
}

namespace detail {

namespace {

// The single root of the increasing cubic 2c^2 z^3 + k z - y1 (k > 0), by Newton from `start`
// safeguarded by the bracket [min(0, y1/k), max(0, y1/k)] that holds the root.
double monotone_root(double c2x2, double k, double y1, double start) {
  const double e = y1 / k;
  double lo = std::min(0.0, e), hi = std::max(0.0, e);
  double z = start > lo && start < hi ? start : e;
  for (int i = 0; i < kNewtonSteps; ++i) {
    const double f = (c2x2 * z * z + k) * z - y1;
    if (f == 0.0) return z;
    if (f > 0.0)
      hi = z;
    else
      lo = z;
    const double step = f / (3.0 * c2x2 * z * z + k);
    double next = z - step;
    if (!(next >= lo && next <= hi)) {
      next = 0.5 * (lo + hi);
    } else if (std::abs(step) <= 1e-8 * (1.0 + std::abs(z))) {
      // Quadratic convergence: a Newton step this small leaves an error of order step^2 ~ 1e-16.
      return next;
    }
    z = next;
  }
  return z;
}

// The projection of (y1, y2) onto y2 = c y1^2 + b solves the cubic 2c^2 z^3 + k z - y1 = 0 with
// k = 2c(b - y2) + 1; it is monotone (one root, whatever the rule) unless c = 0 or k <= 0.
double cubic_slope(double c, double b, double y2) { return 2.0 * c * (b - y2) + 1.0; }
bool monotone(double c, double k) { return !(c == 0.0 || k <= 0.0); }

// The projection's single root z: its distance to (y1, y2), every field but the arc length l1[0].
RootSet single_foot(double c, double b, double y1, double y2, double z) {
  const double dz = z - y1, dy = c * z * z + b - y2;
  RootSet r;
  r.count = 1;
  r.z[0] = z;
  r.l2[0] = std::sqrt(dz * dz + dy * dy);
  return r;
}

}  // namespace

// project_roots with a warm start: when the cubic is monotone (one root, whatever the rule) the
// root is found by Newton from `hint` (the foot on the previous curve), else curve::project.
RootSet project_roots_from(double c, double b, double y1, double y2, curve::ProjectionRule rule, double hint) {
  const double k = cubic_slope(c, b, y2);
  if (!monotone(c, k)) return project_roots(c, b, y1, y2, rule);
  RootSet r = single_foot(c, b, y1, y2, monotone_root(2.0 * c * c, k, y1, hint));
  r.l1[0] = arc_length_kernel(c, r.z[0]);
  return r;
}

void project_batch(double c, double b, const double* y1, const double* y2, const double* hint, std::size_t count,
                   curve::ProjectionRule rule, RootSet* out, BatchScratch& scratch) {
  // The points whose cubic is monotone go to one batch of Newton roots.
  NewtonScratch& newton = scratch.newton;
  newton.k.clear();
  newton.y1.clear();
  newton.start.clear();
  scratch.at.clear();
  for (std::size_t j = 0; j < count; ++j) {
    const double k = cubic_slope(c, b, y2[j]);
    if (!monotone(c, k)) {
      out[j] = project_roots(c, b, y1[j], y2[j], rule);
      continue;
    }
    newton.k.push_back(k);
    newton.y1.push_back(y1[j]);
    newton.start.push_back(hint[j]);
    scratch.at.push_back(j);
  }
  const std::size_t m = scratch.at.size();
  scratch.z.resize(m);
  scratch.l1.resize(m);
  monotone_roots(2.0 * c * c, newton, scratch.z.data());
  arc_lengths(c, scratch.z.data(), m, scratch.l1.data());
  for (std::size_t q = 0; q < m; ++q) {
    const std::size_t j = scratch.at[q];
    out[j] = single_foot(c, b, y1[j], y2[j], scratch.z[q]);
    out[j].l1[0] = scratch.l1[q];
  }
}

// Accumulates one sample's contribution to the second moments (method.md §2.4.6).
void add_second_moments(const RootSet& g, double w, double prev_s1, double prev_s2, RootWeights rw, double& a1,
                        double& a2) {
  if (g.count == 1) {
    a1 += w * g.l1[0] * g.l1[0];
    a2 += w * g.l2[0] * g.l2[0];
    return;
  }
  double t1[3] = {0, 0, 0}, t2[3] = {0, 0, 0}, tj[3] = {0, 0, 0};
  for (int j = 0; j < g.count; ++j) {
    const auto u = static_cast<std::size_t>(j);
    t1[j] = -0.5 * g.l1[u] * g.l1[u] / prev_s1;
    t2[j] = -0.5 * g.l2[u] * g.l2[u] / prev_s2;
    tj[j] = t1[j] + t2[j];
  }
  const double n1 = log_sum_exp(rw == RootWeights::kJoint ? tj : t1, g.count);
  const double n2 = log_sum_exp(rw == RootWeights::kJoint ? tj : t2, g.count);
  for (int j = 0; j < g.count; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const double r1 = std::exp((rw == RootWeights::kJoint ? tj[j] : t1[j]) - n1);
    const double r2 = std::exp((rw == RootWeights::kJoint ? tj[j] : t2[j]) - n2);
    a1 += w * r1 * g.l1[u] * g.l1[u];
    a2 += w * r2 * g.l2[u] * g.l2[u];
  }
}

// log of Eq. 11's sum over the roots without the normaliser, clamped at kLogFloor (the E-step's
// value of log p minus log alpha and the normaliser).
double log_kernel(const RootSet& g, double inv_s1, double inv_s2) {
  double t[3] = {0.0, 0.0, 0.0};
  for (int j = 0; j < g.count; ++j) {
    const auto v = static_cast<std::size_t>(j);
    t[j] = -0.5 * (g.l1[v] * g.l1[v] * inv_s1 + g.l2[v] * g.l2[v] * inv_s2);
  }
  return std::max(g.count == 1 ? t[0] : log_sum_exp(t, g.count), kLogFloor);
}
}  // namespace detail

AxisVariances axis_second_moments(const Eigen::Ref<const Eigen::MatrixXd>& X,
                                  const Eigen::Ref<const Eigen::VectorXd>& w, const Component& axis,
                                  double previous_sigma1, double previous_sigma2, curve::ProjectionRule rule,
                                  RootWeights root_weights, double sigma_min2) {
  double a1 = 0, a2 = 0, total = 0;
  for (Eigen::Index n = 0; n < X.rows(); ++n) {
    if (!(w[n] > 0.0)) continue;
    const Eigen::Vector2d y = axis.rotation * (Eigen::Vector2d(X(n, 0), X(n, 1)) - axis.translation);
    add_second_moments(project_roots(axis.curvature, axis.offset, y[0], y[1], rule), w[n], previous_sigma1,
                       previous_sigma2, root_weights, a1, a2);
    total += w[n];
  }
  if (!(total > 0.0)) return {sigma_min2, sigma_min2};
  return {std::max(a1 / total, sigma_min2), std::max(a2 / total, sigma_min2)};
}

void complete_curved(Component& k) {
  k.type = AxisType::kCurved;
  k.mean = k.translation + k.rotation.transpose() * Eigen::Vector2d(0.0, k.offset);
  k.covariance = k.rotation.transpose() * Eigen::Vector2d(k.sigma1, k.sigma2).asDiagonal() * k.rotation;
}

}  // namespace inklearn::curved
