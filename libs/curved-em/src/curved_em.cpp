// The curved-axis EM engine (method.md §2). Sections: geometry building blocks, the working
// component state, the pruned E-step, the M-step, initialisation, the EM loop, BIC selection and
// the plugin parameter glue. Hot loops are allocation-free and single-threaded.
#include "inklearn/curved_em/curved_em.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/rng.hpp"

namespace inklearn::curved {
namespace {

constexpr double kLog2Pi = 1.8378770664093454836;
constexpr double kLogFloor = -700.0;  // method.md §2.3.6, as in Mixture
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int max_roots(curve::ProjectionRule rule) {
  switch (rule) {
    case curve::ProjectionRule::kNearest:
      return 1;
    case curve::ProjectionRule::kMinima:
      return 2;
    case curve::ProjectionRule::kAllRoots:
      return 3;
  }
  return 3;
}

// log(sum_j exp(a_j)) of up to three values.
double log_sum_exp(const double* a, int n) {
  double top = a[0];
  for (int j = 1; j < n; ++j) top = std::max(top, a[j]);
  double s = 0.0;
  for (int j = 0; j < n; ++j) s += std::exp(a[j] - top);
  return top + std::log(s);
}

}  // namespace

// ---- Geometry building blocks ------------------------------------------------------------------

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

namespace {

// Sums of the weighted normal equations of y2 = c y1^2 + b (method.md §2.4.4).
struct ParabolaSums {
  double s40 = 0, s20 = 0, s00 = 0, s21 = 0, s01 = 0;
  void add(double y1, double y2, double w) {
    const double q = y1 * y1;
    s40 += w * q * q;
    s20 += w * q;
    s00 += w;
    s21 += w * q * y2;
    s01 += w * y2;
  }
  Parabola solve() const {  // pseudo-inverse: all y1 = 0 gives c = 0
    Eigen::Matrix2d A;
    A << s40, s20, s20, s00;
    const Eigen::Vector2d cb = A.completeOrthogonalDecomposition().solve(Eigen::Vector2d(s21, s01));
    return {cb[0], cb[1]};
  }
};

}  // namespace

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

namespace {

// Signed arc length as curve::arc_length, with asinh(a) = log(a + sqrt(1 + a^2)) for a >= 2e-4
// (one log instead of log1p; relative difference below 1e-12).
double fast_arc_length(double c, double z) {
  const double a = 2.0 * std::abs(c) * z;
  if (std::abs(a) < 2e-4) return z + (2.0 / 3.0) * c * c * z * z * z;
  const double r = std::sqrt(1.0 + a * a);
  return 0.5 * z * r + std::copysign(std::log(std::abs(a) + r), a) / (4.0 * std::abs(c));
}

// The single root of the increasing cubic 2c^2 z^3 + k z - y1 (k > 0), by Newton from `start`
// safeguarded by the bracket [min(0, y1/k), max(0, y1/k)] that holds the root.
double monotone_root(double c2x2, double k, double y1, double start) {
  const double e = y1 / k;
  double lo = std::min(0.0, e), hi = std::max(0.0, e);
  double z = start > lo && start < hi ? start : e;
  for (int i = 0; i < 60; ++i) {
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

// project_roots with a warm start: when the cubic is monotone (one root, whatever the rule) the
// root is found by Newton from `hint` (the foot on the previous curve), else curve::project.
RootSet project_roots_from(double c, double b, double y1, double y2, curve::ProjectionRule rule, double hint) {
  const double k = 2.0 * c * (b - y2) + 1.0;
  if (c == 0.0 || k <= 0.0) return project_roots(c, b, y1, y2, rule);
  RootSet r;
  r.count = 1;
  const double z = monotone_root(2.0 * c * c, k, y1, hint);
  const double dz = z - y1, dy = c * z * z + b - y2;
  r.z[0] = z;
  r.l1[0] = fast_arc_length(c, z);
  r.l2[0] = std::sqrt(dz * dz + dy * dy);
  return r;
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

}  // namespace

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

// ---- Working state ----------------------------------------------------------------------------

namespace {

/// One component as the engine iterates it.
struct Work {
  AxisType type = AxisType::kLinear;
  double alpha = 0.0;
  Eigen::Vector2d T = Eigen::Vector2d::Zero();
  Eigen::Matrix2d Q = Eigen::Matrix2d::Identity();
  double c = 0.0, b = 0.0, s1 = 1.0, s2 = 1.0;
  Eigen::Matrix2d S = Eigen::Matrix2d::Identity();  // LINEAR covariance
  double lambda_major = 1.0;
  int disagree = 0;           // hysteresis counter of the degenerate rule
  std::uint32_t version = 0;  // curve version: keys the projection cache
  // Derived by prepare():
  double log_norm = 0.0;  // log alpha + log of the density's normaliser
  double inv_s1 = 1.0, inv_s2 = 1.0;
  double p00 = 1.0, p01 = 0.0, p11 = 1.0;  // LINEAR precision
};

void prepare(Work& k) {
  const double log_alpha = k.alpha > 0.0 ? std::log(k.alpha) : kNegInf;
  if (k.type == AxisType::kCurved) {
    k.inv_s1 = 1.0 / k.s1;
    k.inv_s2 = 1.0 / k.s2;
    k.log_norm = log_alpha - kLog2Pi - 0.5 * std::log(k.s1 * k.s2);
  } else {
    const double det = k.S.determinant();
    k.p00 = k.S(1, 1) / det;
    k.p11 = k.S(0, 0) / det;
    k.p01 = -0.5 * (k.S(0, 1) + k.S(1, 0)) / det;
    k.log_norm = log_alpha - kLog2Pi - 0.5 * std::log(det);
  }
}

Component to_component(const Work& k) {
  Component out;
  out.weight = k.alpha;
  out.translation = k.T;
  out.rotation = k.Q;  // for LINEAR too: the rows are the eigenvectors of S (S = Q^T diag Q + reg I)
  out.sigma1 = k.s1;
  out.sigma2 = k.s2;
  if (k.type == AxisType::kCurved) {
    out.curvature = k.c;
    out.offset = k.b;
    complete_curved(out);
  } else {
    out.type = AxisType::kLinear;
    out.mean = k.T;
    out.covariance = k.S;
  }
  return out;
}

Work from_component(const Component& c) {
  Work k;
  k.type = c.type;
  k.alpha = c.weight;
  if (c.type == AxisType::kCurved) {
    k.T = c.translation;
    k.Q = c.rotation;
    k.c = c.curvature;
    k.b = c.offset;
    k.s1 = c.sigma1;
    k.s2 = c.sigma2;
  } else {
    k.T = c.mean.head<2>();
    k.Q = c.rotation;
    k.S = c.covariance.topLeftCorner<2, 2>();
    k.s1 = c.sigma1;
    k.s2 = c.sigma2;
  }
  prepare(k);
  return k;
}

// Projection results of (component, sample) pairs for the current curve version of each component:
// computed once per curve, used by the variance pass of the M-step and by the next E-step.
class ProjectionCache {
 public:
  void reset(int k, Eigen::Index n) {
    n_ = n;
    roots_.assign(static_cast<std::size_t>(k) * static_cast<std::size_t>(n), RootSet{});
    stamp_.assign(roots_.size(), 0u);
  }
  const RootSet& get(int i, Eigen::Index n, const Work& k, double y1, double y2, curve::ProjectionRule rule) {
    const std::size_t at = index(i, n);
    if (stamp_[at] != k.version) {
      roots_[at] = project_roots_from(k.c, k.b, y1, y2, rule, hint(i, n));
      stamp_[at] = k.version;
    }
    return roots_[at];
  }
  /// The foot abscissa of the entry's curve, the warm start of the next projection (NaN: none).
  double hint(int i, Eigen::Index n) const {
    const std::size_t at = index(i, n);
    return stamp_[at] != 0 ? roots_[at].z[0] : std::numeric_limits<double>::quiet_NaN();
  }
  void put(int i, Eigen::Index n, std::uint32_t version, const RootSet& roots) {
    const std::size_t at = index(i, n);
    roots_[at] = roots;
    stamp_[at] = version;
  }

 private:
  std::size_t index(int i, Eigen::Index n) const {
    return static_cast<std::size_t>(i) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(n);
  }

  Eigen::Index n_ = 0;
  std::vector<RootSet> roots_;
  std::vector<std::uint32_t> stamp_;
};

// ---- E-step ------------------------------------------------------------------------------------

// Upper bound of log(alpha p) of a CURVED component at local point y (see docs/curved-mixtures.md):
// every root has |l1| >= |z| and l2^2 = (y1 - z)^2 + (y2 - b - c z^2)^2, so its exponent is at
// least max(y1^2 / (S1 + S2), min_{u >= 0} u / S1 + (e0 - c u)^2 / S2) with e0 = y2 - b.
double curved_bound(const Work& k, double y1, double y2, double log_roots) {
  const double a = y1 * y1 / (k.s1 + k.s2);
  const double e0 = y2 - k.b;
  double h = e0 * e0 * k.inv_s2;
  if (k.c != 0.0) {
    const double u = (e0 - 0.5 * k.s2 * k.inv_s1 / k.c) / k.c;
    if (u > 0.0) {
      const double r = e0 - k.c * u;
      h = u * k.inv_s1 + r * r * k.inv_s2;
    }
  }
  return k.log_norm + log_roots - 0.5 * std::max(a, h);
}

/// Samples with a non-zero posterior, per component (the M-step's sparse loops).
using ActiveSets = std::vector<std::vector<Eigen::Index>>;

/// Evaluates log(alpha_i p_i(x_n)) for all pairs with pruning; fills lw (K x N, -inf = pruned),
/// the posteriors (K x N; 0 below e^-prune of the sample's best term), their active sets and
/// log p(x_n); returns the log-likelihood.
class EStep {
 public:
  EStep(curve::ProjectionRule rule, double prune) : rule_(rule), prune_(prune), log_roots_(std::log(max_roots(rule))) {}

  double run(const Eigen::Ref<const Eigen::MatrixXd>& X, const std::vector<Work>& comps, ProjectionCache& cache,
             Eigen::MatrixXd& lw, Eigen::MatrixXd& post, Eigen::VectorXd& logp, ActiveSets& active) {
    const int K = static_cast<int>(comps.size());
    const Eigen::Index N = X.rows();
    lw.resize(K, N);
    post.resize(K, N);
    active.resize(static_cast<std::size_t>(K));
    for (auto& a : active) a.clear();
    logp.resize(N);
    bound_.resize(static_cast<std::size_t>(K));
    y1_.resize(static_cast<std::size_t>(K));
    y2_.resize(static_cast<std::size_t>(K));
    double total = 0.0;
    for (Eigen::Index n = 0; n < N; ++n) {
      const double x0 = X(n, 0), x1 = X(n, 1);
      double best = kNegInf;
      int first = -1;
      for (int i = 0; i < K; ++i) {
        const Work& k = comps[static_cast<std::size_t>(i)];
        const auto u = static_cast<std::size_t>(i);
        const double d0 = x0 - k.T[0], d1 = x1 - k.T[1];
        if (k.type == AxisType::kLinear) {
          const double maha = k.p00 * d0 * d0 + 2.0 * k.p01 * d0 * d1 + k.p11 * d1 * d1;
          lw(i, n) = k.log_norm + std::max(-0.5 * maha, kLogFloor);
          best = std::max(best, lw(i, n));
          bound_[u] = kNegInf;
          continue;
        }
        y1_[u] = k.Q(0, 0) * d0 + k.Q(0, 1) * d1;
        y2_[u] = k.Q(1, 0) * d0 + k.Q(1, 1) * d1;
        bound_[u] = curved_bound(k, y1_[u], y2_[u], log_roots_);
        if (first < 0 || bound_[u] > bound_[static_cast<std::size_t>(first)]) first = i;
      }
      if (first >= 0) {
        const auto f = static_cast<std::size_t>(first);
        lw(first, n) = bound_[f] < best - prune_ ? kNegInf : exact(first, n, comps, cache);
        best = std::max(best, lw(first, n));
        for (int i = 0; i < K; ++i) {
          const auto u = static_cast<std::size_t>(i);
          if (i == first || comps[u].type == AxisType::kLinear) continue;
          if (bound_[u] < best - prune_) {
            lw(i, n) = kNegInf;
            continue;
          }
          lw(i, n) = exact(i, n, comps, cache);
          best = std::max(best, lw(i, n));
        }
      }
      double s = 0.0;
      for (int i = 0; i < K; ++i) {
        if (lw(i, n) < best - prune_) {
          post(i, n) = 0.0;
          continue;
        }
        const double e = std::exp(lw(i, n) - best);
        post(i, n) = e;
        s += e;
        active[static_cast<std::size_t>(i)].push_back(n);
      }
      const double inv = 1.0 / s;
      for (int i = 0; i < K; ++i) post(i, n) *= inv;
      logp[n] = best + std::log(s);
      total += logp[n];
    }
    return total;
  }

 private:
  double exact(int i, Eigen::Index n, const std::vector<Work>& comps, ProjectionCache& cache) {
    const auto u = static_cast<std::size_t>(i);
    const Work& k = comps[u];
    return k.log_norm + log_kernel(cache.get(i, n, k, y1_[u], y2_[u], rule_), k.inv_s1, k.inv_s2);
  }

  curve::ProjectionRule rule_;
  double prune_;
  double log_roots_;
  std::vector<double> bound_, y1_, y2_;
};

// ---- M-step ------------------------------------------------------------------------------------

struct MStepInput {
  const Eigen::MatrixXd* omega = nullptr;   // K x N M-step weights (posteriors or u^m)
  const Eigen::VectorXd* mixing = nullptr;  // K unnormalised mixing masses
  bool first = false;                       // first M-step: types from the test, no hysteresis
  const ActiveSets* active = nullptr;       // samples with omega > 0 per component (nullptr: all)
};

class MStep {
 public:
  explicit MStep(const Options& o) : o_(o) {}

  /// A curve version never handed out before (keys the projection cache).
  std::uint32_t fresh_version() { return ++versions_; }

  /// m_step_guard: component M-steps so far in which the previous curve was kept.
  int guard_kept() const { return guard_kept_; }

  /// Updates every component in place (weights, frame, parabola, type, variances).
  void run(const Eigen::Ref<const Eigen::MatrixXd>& X, std::vector<Work>& comps, ProjectionCache& cache,
           const MStepInput& in) {
    const int K = static_cast<int>(comps.size());
    const double mass = in.mixing->sum();
    if (o_.lsfm_assignment == LsfmAssignment::kHard) {
      hard_.resize(X.rows());
      for (Eigen::Index n = 0; n < X.rows(); ++n) in.omega->col(n).maxCoeff(&hard_[n]);
    }
    for (int i = 0; i < K; ++i) {
      Work& k = comps[static_cast<std::size_t>(i)];
      k.alpha = (*in.mixing)[i] / mass;
      update(X, i, k, cache, in);
      prepare(k);
    }
  }

 private:
  // Calls f(n) for the samples that can have a non-zero weight in component i.
  template <class F>
  static void for_samples(const MStepInput& in, int i, Eigen::Index N, F&& f) {
    if (in.active != nullptr) {
      for (const Eigen::Index n : (*in.active)[static_cast<std::size_t>(i)]) f(n);
    } else {
      for (Eigen::Index n = 0; n < N; ++n) f(n);
    }
  }

  double frame_weight(const MStepInput& in, int i, Eigen::Index n) const {
    if (o_.lsfm_assignment == LsfmAssignment::kHard) return hard_[n] == i ? 1.0 : 0.0;
    return (*in.omega)(i, n);
  }

  // Calls f(n, m) for the samples of component i with a positive M-step weight, m = 0, 1, ...
  template <class F>
  static void for_weighted(const MStepInput& in, int i, Eigen::Index N, F&& f) {
    std::size_t m = 0;
    for_samples(in, i, N, [&](Eigen::Index n) {
      if ((*in.omega)(i, n) > 0.0) f(n, m++);
    });
  }

  // Local coordinates of sample n in the frame of `axis`.
  static Eigen::Vector2d local(const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Index n, const Work& axis) {
    const double d0 = X(n, 0) - axis.T[0], d1 = X(n, 1) - axis.T[1];
    return {axis.Q(0, 0) * d0 + axis.Q(0, 1) * d1, axis.Q(1, 0) * d0 + axis.Q(1, 1) * d1};
  }

  // sigma1, sigma2 of component i's M-step weights about a curve whose projections roots(n, m)
  // gives (root weights from prev1, prev2) and, when `score`, the weighted log-density
  // sum_n w_n log p_i(x_n) with them.
  struct AxisFit {
    double s1 = 0.0, s2 = 0.0, score = kNegInf;
  };
  template <class Roots>
  AxisFit axis_fit(const MStepInput& in, int i, Eigen::Index N, double prev1, double prev2, bool score,
                   Roots&& roots) const {
    double a1 = 0, a2 = 0, wt = 0;
    for_weighted(in, i, N, [&](Eigen::Index n, std::size_t m) {
      const double w = (*in.omega)(i, n);
      add_second_moments(roots(n, m), w, prev1, prev2, o_.root_weights, a1, a2);
      wt += w;
    });
    AxisFit out;
    out.s1 = std::max(a1 / wt, o_.sigma_min2) + o_.reg_covar;
    out.s2 = std::max(a2 / wt, o_.sigma_min2) + o_.reg_covar;
    if (!score) return out;
    const double inv1 = 1.0 / out.s1, inv2 = 1.0 / out.s2;
    double sum = 0.0;
    for_weighted(in, i, N, [&](Eigen::Index n, std::size_t m) {
      sum += (*in.omega)(i, n) * log_kernel(roots(n, m), inv1, inv2);
    });
    out.score = sum - wt * (kLog2Pi + 0.5 * std::log(out.s1 * out.s2));
    return out;
  }

  void update(const Eigen::Ref<const Eigen::MatrixXd>& X, int i, Work& k, ProjectionCache& cache,
              const MStepInput& in) {
    const Eigen::Index N = X.rows();
    const Work before = k;
    // Steps 2-3: weighted mean, covariance (one pass, sums taken about the previous T) and PCA frame.
    const double o0 = k.T[0], o1 = k.T[1];
    double w0 = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    for_samples(in, i, N, [&](Eigen::Index n) {
      const double w = frame_weight(in, i, n);
      if (w <= 0.0) return;
      const double dx = X(n, 0) - o0, dy = X(n, 1) - o1;
      w0 += w;
      sx += w * dx;
      sy += w * dy;
      sxx += w * dx * dx;
      sxy += w * dx * dy;
      syy += w * dy * dy;
    });
    if (!(w0 > 0.0)) return;  // an empty component: handled by the caller's empty policy
    const double mx = sx / w0, my = sy / w0;
    k.T = Eigen::Vector2d(o0 + mx, o1 + my);
    Eigen::Matrix2d C;
    C << std::max(sxx / w0 - mx * mx, 0.0), sxy / w0 - mx * my, sxy / w0 - mx * my, std::max(syy / w0 - my * my, 0.0);
    const Eigen::Vector2d previous = k.Q.row(0).transpose();
    const Frame f = principal_frame(C, in.first ? nullptr : &previous);
    k.Q = f.rotation;
    k.lambda_major = f.lambda_major;
    // Step 4: parabola least squares in the new frame.
    ParabolaSums sums;
    for_samples(in, i, N, [&](Eigen::Index n) {
      const double w = frame_weight(in, i, n);
      if (w <= 0.0) return;
      const double d0 = X(n, 0) - k.T[0], d1 = X(n, 1) - k.T[1];
      sums.add(k.Q(0, 0) * d0 + k.Q(0, 1) * d1, k.Q(1, 0) * d0 + k.Q(1, 1) * d1, w);
    });
    const Parabola cb = sums.solve();
    // §2.5: degenerate rule with hysteresis.
    const bool test_curved = o_.curved && curvature_test(cb.c, f.lambda_major);
    const bool is_curved = k.type == AxisType::kCurved;
    if (in.first) {
      k.type = test_curved ? AxisType::kCurved : AxisType::kLinear;
      k.disagree = 0;
    } else if (test_curved != is_curved) {
      if (++k.disagree >= o_.hysteresis) {
        k.type = test_curved ? AxisType::kCurved : AxisType::kLinear;
        k.disagree = 0;
      }
    } else {
      k.disagree = 0;
    }
    const double floor = o_.sigma_min2;
    if (k.type == AxisType::kLinear) {
      k.c = k.b = 0.0;
      k.s1 = std::max(f.lambda_major, floor) + o_.reg_covar;
      k.s2 = std::max(f.lambda_minor, floor) + o_.reg_covar;
      k.S = k.Q.transpose() * Eigen::Vector2d(k.s1, k.s2).asDiagonal() * k.Q;
      return;
    }
    // Steps 5-6: second moments on the updated axis, root weights from the previous variances.
    const double prev1 = in.first || !(k.s1 > 0.0) ? std::max(f.lambda_major, floor) : k.s1;
    const double prev2 = in.first || !(k.s2 > 0.0) ? std::max(f.lambda_minor, floor) : k.s2;
    k.c = cb.c;
    k.b = cb.b;
    k.version = fresh_version();
    const auto cached = [&](const Work& axis) {
      return [&, a = &axis](Eigen::Index n, std::size_t) -> const RootSet& {
        const Eigen::Vector2d y = local(X, n, *a);
        return cache.get(i, n, *a, y[0], y[1], o_.projection);
      };
    };
    if (!o_.m_step_guard || in.first || before.type != AxisType::kCurved) {
      const AxisFit proposal = axis_fit(in, i, N, prev1, prev2, false, cached(k));
      k.s1 = proposal.s1;
      k.s2 = proposal.s2;
      return;
    }
    // m_step_guard (generalised EM): a CURVED component that stays CURVED keeps its previous
    // curve, with sigma1, sigma2 re-estimated on the current weights, when that scores a higher
    // weighted log-density than the proposal. The previous curve's projections are the cache
    // entries of the E-step; the proposal's go to a scratch buffer (warm-started from them) and
    // into the cache only if the proposal is kept.
    const AxisFit kept = axis_fit(in, i, N, prev1, prev2, true, cached(before));
    scratch_.clear();
    for_weighted(in, i, N, [&](Eigen::Index n, std::size_t) {
      const Eigen::Vector2d y = local(X, n, k);
      scratch_.push_back(project_roots_from(k.c, k.b, y[0], y[1], o_.projection, cache.hint(i, n)));
    });
    const AxisFit proposal = axis_fit(in, i, N, prev1, prev2, true,
                                      [&](Eigen::Index, std::size_t m) -> const RootSet& { return scratch_[m]; });
    if (kept.score > proposal.score) {
      const int disagree = k.disagree;
      k = before;  // with its curve version: its cache entries are still exact
      k.disagree = disagree;
      k.s1 = kept.s1;
      k.s2 = kept.s2;
      ++guard_kept_;
      return;
    }
    for_weighted(in, i, N, [&](Eigen::Index n, std::size_t m) { cache.put(i, n, k.version, scratch_[m]); });
    k.s1 = proposal.s1;
    k.s2 = proposal.s2;
  }

  bool curvature_test(double c, double lambda_major) const {
    if (o_.curvature_test == CurvatureTest::kAbsolute) return std::abs(c) >= o_.epsilon;
    return std::abs(c) * 2.0 * std::sqrt(std::max(lambda_major, 0.0)) >= o_.kappa_min;
  }

  const Options& o_;
  Eigen::VectorXi hard_;
  std::vector<RootSet> scratch_;  // m_step_guard: the proposal's projections until it is kept
  std::uint32_t versions_ = 0;
  int guard_kept_ = 0;
};

// ---- Initialisation ----------------------------------------------------------------------------

double squared_distance(const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Index n, const Eigen::Vector2d& c) {
  const double dx = X(n, 0) - c[0], dy = X(n, 1) - c[1];
  return dx * dx + dy * dy;
}

// k-means++ seeds (D^2 sampling); d2 is a work buffer (length N).
std::vector<Eigen::Vector2d> kmeanspp_seeds(const Eigen::Ref<const Eigen::MatrixXd>& X, int K, Rng& rng,
                                            Eigen::VectorXd& d2) {
  const Eigen::Index N = X.rows();
  std::vector<Eigen::Vector2d> centres;
  centres.reserve(static_cast<std::size_t>(K));
  const auto first = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(N)));
  centres.emplace_back(X(first, 0), X(first, 1));
  d2.resize(N);
  for (Eigen::Index n = 0; n < N; ++n) d2[n] = squared_distance(X, n, centres[0]);
  while (static_cast<int>(centres.size()) < K) {
    const double total = d2.sum();
    Eigen::Index pick = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(N)));
    if (total > 0.0) {
      double target = rng.uniform() * total;
      for (pick = 0; pick < N - 1; ++pick) {
        target -= d2[pick];
        if (target < 0.0) break;
      }
    }
    centres.emplace_back(X(pick, 0), X(pick, 1));
    for (Eigen::Index n = 0; n < N; ++n) d2[n] = std::min(d2[n], squared_distance(X, n, centres.back()));
  }
  return centres;
}

// Lloyd's k-means (assign every sample to its nearest centre, lowest index on ties; move every
// non-empty centre to its samples' mean; until no label changes, at most 100 passes), computed
// with Hamerly's bounds (2010): per sample an upper bound u of the distance to its centre and a
// lower bound l of the distance to every other centre, moved by the centre shifts. A sample whose
// u is below max(l, half the distance from its centre to the nearest other one) by more than the
// rounding margin cannot change label and is skipped; the others are assigned exactly as Lloyd
// does. The cluster sums are updated by the samples that change label only, so for integer
// coordinates (pixels) labels, centres and SSE are Lloyd's bit for bit, otherwise to round-off.
class Lloyd {
 public:
  /// Runs from `centres` (updated in place); fills labels and returns the SSE of the last pass.
  double run(const Eigen::Ref<const Eigen::MatrixXd>& X, std::vector<Eigen::Vector2d>& centres,
             Eigen::VectorXi& labels) {
    const Eigen::Index N = X.rows();
    const int K = static_cast<int>(centres.size());
    const auto k = static_cast<std::size_t>(K);
    labels.setConstant(N, -1);
    upper_.resize(N);
    lower_.resize(N);
    sums_.resize(k);
    counts_.resize(k);
    shift_.resize(k);
    half_gap_.resize(k);
    // Distances of the bounds can be off by a few ulps of the data's extent: skip with a margin.
    const double margin = 1e-10 * (X.cwiseAbs().maxCoeff() + 1.0);
    double sse = 0.0;
    for (int iter = 0; iter < 100; ++iter) {
      bool changed = false;
      if (iter > 0) {
        double top = 0.0, second = 0.0;
        int top_i = -1;
        for (std::size_t i = 0; i < k; ++i) {
          if (shift_[i] > top) {
            second = top;
            top = shift_[i];
            top_i = static_cast<int>(i);
          } else if (shift_[i] > second) {
            second = shift_[i];
          }
        }
        for (std::size_t i = 0; i < k; ++i) {
          double gap = std::numeric_limits<double>::infinity();
          for (std::size_t j = 0; j < k; ++j)
            if (j != i) gap = std::min(gap, (centres[i] - centres[j]).squaredNorm());
          half_gap_[i] = 0.5 * std::sqrt(gap);
        }
        for (Eigen::Index n = 0; n < N; ++n) {
          const auto a = static_cast<std::size_t>(labels[n]);
          upper_[n] += shift_[a];
          lower_[n] -= static_cast<int>(a) == top_i ? second : top;
          const double bound = std::max(lower_[n], half_gap_[a]);
          if (upper_[n] + margin < bound) continue;
          upper_[n] = std::sqrt(squared_distance(X, n, centres[a]));
          if (upper_[n] + margin < bound) continue;
          if (!assign(X, n, centres, labels)) continue;
          changed = true;
          const auto b = static_cast<std::size_t>(labels[n]);
          const Eigen::Vector2d x(X(n, 0), X(n, 1));
          sums_[a] -= x;
          counts_[a] -= 1.0;
          sums_[b] += x;
          counts_[b] += 1.0;
        }
      } else {
        std::fill(sums_.begin(), sums_.end(), Eigen::Vector2d::Zero());
        std::fill(counts_.begin(), counts_.end(), 0.0);
        for (Eigen::Index n = 0; n < N; ++n) {
          changed |= assign(X, n, centres, labels);
          const auto a = static_cast<std::size_t>(labels[n]);
          sums_[a] += Eigen::Vector2d(X(n, 0), X(n, 1));
          counts_[a] += 1.0;
        }
      }
      if (!changed || iter == 99) {
        sse = 0.0;
        for (Eigen::Index n = 0; n < N; ++n)
          sse += squared_distance(X, n, centres[static_cast<std::size_t>(labels[n])]);
      }
      if (!changed) break;
      for (std::size_t i = 0; i < k; ++i) {
        shift_[i] = 0.0;
        if (counts_[i] > 0) {
          const Eigen::Vector2d c = sums_[i] / counts_[i];
          shift_[i] = (c - centres[i]).norm();
          centres[i] = c;
        }
      }
    }
    return sse;
  }

 private:
  // Exact assignment of sample n (Lloyd's loop); sets its bounds. Returns whether its label changed.
  bool assign(const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Index n, const std::vector<Eigen::Vector2d>& centres,
              Eigen::VectorXi& labels) {
    int arg = 0;
    double best = squared_distance(X, n, centres[0]), second = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < centres.size(); ++i) {
      const double d = squared_distance(X, n, centres[i]);
      if (d < best) {
        second = best;
        best = d;
        arg = static_cast<int>(i);
      } else if (d < second) {
        second = d;
      }
    }
    upper_[n] = std::sqrt(best);
    lower_[n] = std::sqrt(second);
    const bool changed = labels[n] != arg;
    labels[n] = arg;
    return changed;
  }

  Eigen::VectorXd upper_, lower_;
  std::vector<Eigen::Vector2d> sums_;
  std::vector<double> counts_, shift_, half_gap_;
};

// Initial M-step weights (K x N) of the chosen init.
Eigen::MatrixXd initial_weights(const Eigen::Ref<const Eigen::MatrixXd>& X, const Options& o, Rng& rng) {
  const Eigen::Index N = X.rows();
  const int K = o.components;
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(K, N);
  if (o.init == Init::kChunks) {
    const WeightedMoments m = weighted_moments(X, Eigen::VectorXd::Ones(N));
    const Frame f = principal_frame(m.covariance);
    Eigen::VectorXd t(N);
    for (Eigen::Index n = 0; n < N; ++n) t[n] = f.rotation.row(0).dot(Eigen::Vector2d(X(n, 0), X(n, 1)) - m.mean);
    std::vector<Eigen::Index> order(static_cast<std::size_t>(N));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return t[a] < t[b]; });
    for (Eigen::Index r = 0; r < N; ++r)
      w(static_cast<Eigen::Index>(r * K / N), order[static_cast<std::size_t>(r)]) = 1.0;
    return w;
  }
  if (o.init == Init::kFcm) {
    Eigen::VectorXd d2;
    std::vector<Eigen::Vector2d> centres = kmeanspp_seeds(X, K, rng, d2);
    // One pass per iteration: memberships, and the u^2-weighted sums of the next centres.
    std::vector<Eigen::Vector2d> sums(static_cast<std::size_t>(K));
    std::vector<double> mass(static_cast<std::size_t>(K));
    for (int iter = 0; iter < 100; ++iter) {
      std::fill(sums.begin(), sums.end(), Eigen::Vector2d::Zero());
      std::fill(mass.begin(), mass.end(), 0.0);
      for (Eigen::Index n = 0; n < N; ++n) {  // m = 2: u_in proportional to 1 / d_in^2
        double* u = w.col(n).data();
        double s = 0.0;
        for (int i = 0; i < K; ++i)
          s += (u[i] = 1.0 / std::max(squared_distance(X, n, centres[static_cast<std::size_t>(i)]), 1e-12));
        const Eigen::Vector2d x(X(n, 0), X(n, 1));
        for (int i = 0; i < K; ++i) {
          u[i] /= s;
          const double u2 = u[i] * u[i];
          sums[static_cast<std::size_t>(i)] += u2 * x;
          mass[static_cast<std::size_t>(i)] += u2;
        }
      }
      double moved = 0.0;
      for (int i = 0; i < K; ++i) {
        const auto u = static_cast<std::size_t>(i);
        const Eigen::Vector2d c = sums[u] / mass[u];
        moved = std::max(moved, (c - centres[u]).norm());
        centres[u] = c;
      }
      if (moved < 1e-6) break;
    }
    return w.array().square().matrix();
  }
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXi labels, best_labels;
  Eigen::VectorXd d2;
  Lloyd lloyd;
  for (int r = 0; r < o.kmeans_restarts; ++r) {
    std::vector<Eigen::Vector2d> centres = kmeanspp_seeds(X, K, rng, d2);
    const double sse = lloyd.run(X, centres, labels);
    if (sse < best) {
      best = sse;
      best_labels.swap(labels);
    }
  }
  for (Eigen::Index n = 0; n < N; ++n) w(best_labels[n], n) = 1.0;
  return w;
}

// ---- EM loop -----------------------------------------------------------------------------------

// Fuzzy memberships (§2.6) from lw; writes u^m into omega and the mixing masses.
void fuzzy_weights(const FuzzyOptions& f, const Eigen::MatrixXd& lw, const std::vector<Work>& comps,
                   Eigen::MatrixXd& omega, Eigen::VectorXd& mixing) {
  const Eigen::Index K = lw.rows(), N = lw.cols();
  const double e = (f.exponent == FuzzyExponent::kInverse ? 1.0 : 2.0) / (f.m - 1.0);
  omega.resize(K, N);
  mixing.setZero(K);
  for (Eigen::Index n = 0; n < N; ++n) {
    // log of the unnormalised membership: -e log d_in
    double top = kNegInf;
    for (Eigen::Index i = 0; i < K; ++i) {
      double v = kNegInf;
      if (lw(i, n) > kNegInf) {
        switch (f.dissimilarity) {
          case Dissimilarity::kProbability:
            v = e * lw(i, n);
            break;
          case Dissimilarity::kNegLog:
            v = -e * std::log(std::max(-lw(i, n), 1e-300));
            break;
          case Dissimilarity::kDistance: {
            const double d = -2.0 * (lw(i, n) - comps[static_cast<std::size_t>(i)].log_norm);
            v = -e * std::log(std::max(d, 1e-12));
            break;
          }
        }
      }
      omega(i, n) = v;
      top = std::max(top, v);
    }
    double s = 0.0;
    for (Eigen::Index i = 0; i < K; ++i) s += std::exp(omega(i, n) - top);
    const double log_s = top + std::log(s);
    for (Eigen::Index i = 0; i < K; ++i) {
      const double log_u = omega(i, n) - log_s;  // u^m = exp(m log u): no pow
      const double um = std::exp(f.m * log_u);
      omega(i, n) = um;
      mixing[i] += f.mixing == FuzzyMixing::kPowered ? um : std::exp(log_u);
    }
  }
}

class Engine {
 public:
  Engine(const Eigen::Ref<const Eigen::MatrixXd>& X, const Options& o)
      : X_(X), o_(o), estep_(o.projection, o.prune_log), mstep_(o) {}

  Result run(std::uint64_t seed) {
    Result res;
    const auto t_init = Clock::now();
    Rng rng(seed);
    const int K = o_.components;
    comps_.assign(static_cast<std::size_t>(K), Work{});
    cache_.reset(K, X_.rows());
    {
      const Eigen::MatrixXd w = initial_weights(X_, o_, rng);
      const Eigen::VectorXd mass = w.rowwise().sum();
      mstep_.run(X_, comps_, cache_, {&w, &mass, true});
      handle_empty(mass, nullptr, res);
    }
    res.init_seconds = seconds_since(t_init);
    bool fuzzy = o_.fuzzy.enabled;
    double best = kNegInf, prev = 0.0;
    int decreases = 0;
    std::vector<Work> best_comps = comps_;
    for (int it = 0; it < o_.max_iter; ++it) {
      const auto t0 = Clock::now();
      const double L = estep_.run(X_, comps_, cache_, lw_, post_, logp_, active_);
      res.trace.push_back(L);
      if (it == 0 || L > best) {
        best = L;
        best_comps = comps_;
      }
      const bool have_prev = it > 0;
      const double rel = have_prev ? std::abs(L - prev) / std::max(std::abs(prev), 1e-300) : 1.0;
      const FuzzySchedule schedule = o_.fuzzy.schedule;
      if (fuzzy && schedule != FuzzySchedule::kOnly &&
          (schedule == FuzzySchedule::kUntilTol ? have_prev && rel < o_.fuzzy.switch_tol
                                                : res.fuzzy_iterations >= o_.fuzzy.iterations))
        fuzzy = false;
      if (!fuzzy || schedule == FuzzySchedule::kOnly) {
        decreases = have_prev && L < prev ? decreases + 1 : 0;
        res.converged = have_prev && rel < o_.tol;
        if (res.converged || decreases >= o_.patience || it + 1 == o_.max_iter) {
          res.iteration_seconds.push_back(seconds_since(t0));
          break;
        }
      }
      prev = L;
      if (fuzzy) {
        ++res.fuzzy_iterations;
        fuzzy_weights(o_.fuzzy, lw_, comps_, omega_, mass_);
        mstep_.run(X_, comps_, cache_, {&omega_, &mass_, false});
      } else {
        mass_ = post_.rowwise().sum();
        mstep_.run(X_, comps_, cache_, {&post_, &mass_, false, &active_});
      }
      handle_empty(mass_, &logp_, res);
      res.iteration_seconds.push_back(seconds_since(t0));
    }
    res.iterations = static_cast<int>(res.trace.size());
    if (o_.m_step_guard) res.guard_kept = mstep_.guard_kept();
    comps_ = best_comps;
    res.log_likelihood = best;
    finish(res);
    return res;
  }

 private:
  // Empty or collapsed components (§2.4.7): re-seed at the worst-explained samples, or drop.
  void handle_empty(const Eigen::VectorXd& mass, const Eigen::VectorXd* logp, Result& res) {
    const int K = static_cast<int>(comps_.size());
    if (K == 1) return;
    const Eigen::Index N = X_.rows();
    const double total = mass.sum();
    const double min_mass = std::min(3.0, 0.5 * static_cast<double>(N) / K);
    std::vector<int> empty;
    for (int i = 0; i < K; ++i)
      if (!(mass[i] >= min_mass) || !(mass[i] / total >= 1e-4)) empty.push_back(i);
    if (empty.empty() || static_cast<int>(empty.size()) == K) return;
    if (o_.empty_policy == EmptyPolicy::kDrop) {
      for (auto it = empty.rbegin(); it != empty.rend(); ++it) comps_.erase(comps_.begin() + *it);
      renormalise();
      cache_.reset(static_cast<int>(comps_.size()), N);
      for (Work& k : comps_) k.version = mstep_.fresh_version();
      return;
    }
    std::vector<Eigen::Index> order(static_cast<std::size_t>(N));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    if (logp != nullptr) {
      const std::size_t m = std::min(order.size(), empty.size());
      std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(m), order.end(),
                        [&](Eigen::Index a, Eigen::Index b) { return (*logp)[a] < (*logp)[b]; });
    }
    const WeightedMoments global = weighted_moments(X_, Eigen::VectorXd::Ones(N));
    const Frame f = principal_frame(global.covariance);
    for (std::size_t r = 0; r < empty.size(); ++r) {
      Work& k = comps_[static_cast<std::size_t>(empty[r])];
      const Eigen::Index n = order[r % order.size()];
      k = Work{};
      k.type = AxisType::kLinear;
      k.alpha = 1.0 / K;
      k.T = Eigen::Vector2d(X_(n, 0), X_(n, 1));
      k.Q = f.rotation;
      k.lambda_major = f.lambda_major / K;
      k.s1 = std::max(f.lambda_major / K, o_.sigma_min2) + o_.reg_covar;
      k.s2 = std::max(f.lambda_minor / K, o_.sigma_min2) + o_.reg_covar;
      k.S = f.rotation.transpose() * Eigen::Vector2d(k.s1, k.s2).asDiagonal() * f.rotation;
      ++res.reseeds;
    }
    renormalise();
  }

  void renormalise() {
    double s = 0.0;
    for (const Work& k : comps_) s += k.alpha;
    for (Work& k : comps_) {
      k.alpha /= s;
      prepare(k);
    }
  }

  void finish(Result& res) {
    std::vector<Component> out;
    out.reserve(comps_.size());
    for (const Work& k : comps_) out.push_back(to_component(k));
    res.mixture = Mixture(2, std::move(out));
    // Axis coordinates at the returned parameters: one more pruned evaluation (cache entries
    // stamped with their curve versions are still exact).
    estep_.run(X_, comps_, cache_, lw_, post_, logp_, active_);
    res.axes = axes_from(post_);
  }

  AxisCoordinates axes_from(const Eigen::MatrixXd& post) {
    const Eigen::Index N = X_.rows();
    AxisCoordinates a;
    a.component.resize(N);
    a.l1.resize(N);
    a.l2.resize(N);
    for (Eigen::Index n = 0; n < N; ++n) {
      int i = 0;
      post.col(n).maxCoeff(&i);
      a.component[n] = i;
      const Work& k = comps_[static_cast<std::size_t>(i)];
      const Eigen::Vector2d y = k.Q * (Eigen::Vector2d(X_(n, 0), X_(n, 1)) - k.T);
      if (k.type == AxisType::kLinear) {
        a.l1[n] = y[0];
        a.l2[n] = std::abs(y[1]);
        continue;
      }
      const RootSet& g = cache_.get(i, n, k, y[0], y[1], o_.projection);
      double t[3] = {0.0, 0.0, 0.0};
      for (int j = 0; j < g.count; ++j) {
        const auto v = static_cast<std::size_t>(j);
        t[j] = -0.5 * (g.l1[v] * g.l1[v] * k.inv_s1 + g.l2[v] * g.l2[v] * k.inv_s2);
      }
      const double norm = log_sum_exp(t, g.count);
      double l1 = 0, l2 = 0;
      for (int j = 0; j < g.count; ++j) {
        const double r = std::exp(t[j] - norm);
        l1 += r * g.l1[static_cast<std::size_t>(j)];
        l2 += r * g.l2[static_cast<std::size_t>(j)];
      }
      a.l1[n] = l1;
      a.l2[n] = l2;
    }
    return a;
  }

  const Eigen::Ref<const Eigen::MatrixXd>& X_;
  const Options& o_;
  EStep estep_;
  MStep mstep_;
  ProjectionCache cache_;
  std::vector<Work> comps_;
  Eigen::MatrixXd lw_, post_, omega_;
  Eigen::VectorXd logp_, mass_;
  ActiveSets active_;
};

void check_input(const Eigen::Ref<const Eigen::MatrixXd>& X, const Options& o) {
  if (X.cols() != 2)
    throw DataError("curved-axis mixture: samples must be N x 2 (u, v); got " + std::to_string(X.cols()) +
                    " columns (use the gmm plugin for other dimensions)");
  if (X.rows() == 0) throw DataError("curved-axis mixture: the sample set is empty");
  if (!X.allFinite()) throw DataError("curved-axis mixture: the sample set has a non-finite value (NaN or inf)");
  if (o.components < 1) throw ConfigError("curved-axis mixture: components must be >= 1");
  if (o.components > X.rows())
    throw DataError("curved-axis mixture: " + std::to_string(o.components) + " components for " +
                    std::to_string(X.rows()) + " samples; components must not exceed the number of samples");
  if (o.max_iter < 1) throw ConfigError("curved-axis mixture: max_iter must be >= 1");
  if (!(o.sigma_min2 > 0.0)) throw ConfigError("curved-axis mixture: sigma_min2 must be > 0");
  if (o.fuzzy.enabled && !(o.fuzzy.m > 1.0)) throw ConfigError("curved-axis mixture: fuzzy_m must be > 1");
  if (o.kmeans_restarts < 1 || o.hysteresis < 1 || o.patience < 1)
    throw ConfigError("curved-axis mixture: kmeans_restarts, hysteresis and patience must be >= 1");
}

}  // namespace

int Result::curved_components() const {
  int n = 0;
  for (const auto& c : mixture.components()) n += c.type == AxisType::kCurved ? 1 : 0;
  return n;
}

nlohmann::json Result::details() const {
  nlohmann::json d = {{"iterations", iterations},
                      {"fuzzy_iterations", fuzzy_iterations},
                      {"em_iterations", iterations - fuzzy_iterations},
                      {"converged", converged},
                      {"log_likelihood", log_likelihood},
                      {"components", mixture.size()},
                      {"curved_components", curved_components()},
                      {"reseeds", reseeds},
                      {"init_seconds", init_seconds},
                      {"iteration_seconds", iteration_seconds}};
  if (guard_kept) d["guard_kept"] = *guard_kept;
  return d;
}

Result fit(const Eigen::Ref<const Eigen::MatrixXd>& X, const Options& options) {
  check_input(X, options);
  return Engine(X, options).run(options.seed);
}

Selection select_components(const Eigen::Ref<const Eigen::MatrixXd>& X, Options options, int k_min, int k_max) {
  if (k_min < 1 || k_min > k_max)
    throw ConfigError("components \"auto\": need 1 <= components_min <= components_max (got " + std::to_string(k_min) +
                      ", " + std::to_string(k_max) + ")");
  k_max = static_cast<int>(std::min<Eigen::Index>(k_max, X.rows()));
  k_min = std::min(k_min, k_max);
  Selection sel;
  double best_bic = std::numeric_limits<double>::infinity();
  const double log_n = std::log(static_cast<double>(X.rows()));
  for (int k = k_min; k <= k_max; ++k) {
    options.components = k;
    Result r = fit(X, options);
    const double bic = -2.0 * r.log_likelihood + r.mixture.free_parameters() * log_n;
    sel.candidates.push_back({k, bic, r.log_likelihood, r.iterations, r.curved_components()});
    if (bic < best_bic) {
      best_bic = bic;
      sel.best = std::move(r);
    }
  }
  return sel;
}

nlohmann::json Selection::details() const {
  nlohmann::json d = best.details();
  nlohmann::json rows = nlohmann::json::array();
  for (const Candidate& c : candidates)
    rows.push_back({{"components", c.components},
                    {"bic", c.bic},
                    {"log_likelihood", c.log_likelihood},
                    {"iterations", c.iterations},
                    {"curved_components", c.curved}});
  d["bic_per_k"] = rows;
  return d;
}

double log_likelihood(const Mixture& m, const Eigen::Ref<const Eigen::MatrixXd>& X, curve::ProjectionRule rule) {
  std::vector<Work> comps;
  for (const Component& c : m.components()) comps.push_back(from_component(c));
  for (Work& k : comps) k.version = 1;
  ProjectionCache cache;
  cache.reset(m.size(), X.rows());
  Eigen::MatrixXd lw, post;
  Eigen::VectorXd logp;
  ActiveSets active;
  return EStep(rule, std::numeric_limits<double>::infinity()).run(X, comps, cache, lw, post, logp, active);
}

AxisCoordinates axis_coordinates(const Mixture& m, const Eigen::Ref<const Eigen::MatrixXd>& X,
                                 curve::ProjectionRule rule) {
  AxisCoordinates a = m.axis_coordinates(X);
  for (Eigen::Index n = 0; n < X.rows(); ++n) {
    const Component& k = m[a.component[n]];
    if (k.type != AxisType::kCurved) continue;
    const Eigen::Vector2d y = k.rotation * (X.row(n).transpose() - k.translation);
    const RootSet g = project_roots(k.curvature, k.offset, y[0], y[1], rule);
    double t[3] = {0.0, 0.0, 0.0};
    for (int j = 0; j < g.count; ++j) {
      const auto v = static_cast<std::size_t>(j);
      t[j] = -0.5 * (g.l1[v] * g.l1[v] / k.sigma1 + g.l2[v] * g.l2[v] / k.sigma2);
    }
    const double norm = log_sum_exp(t, g.count);
    a.l1[n] = a.l2[n] = 0.0;
    for (int j = 0; j < g.count; ++j) {
      const double r = std::exp(t[j] - norm);
      a.l1[n] += r * g.l1[static_cast<std::size_t>(j)];
      a.l2[n] += r * g.l2[static_cast<std::size_t>(j)];
    }
  }
  return a;
}

// ---- Plugin parameters -------------------------------------------------------------------------

namespace {
constexpr double kMaxSeed = 9007199254740992.0;  // 2^53: exact in JSON
}  // namespace

const ParamSpec kEmParams[21] = {
    {"components", ParamType::kInteger, "\"auto\"", 1, 1000, nullptr, true,
     "number of components K, or \"auto\": the lowest BIC over components_min..components_max"},
    {"components_min", ParamType::kInteger, "1", 1, 1000, nullptr, false, "smallest K tried by components \"auto\""},
    {"components_max", ParamType::kInteger, "20", 1, 1000, nullptr, false, "largest K tried by components \"auto\""},
    {"max_iter", ParamType::kInteger, "300", 1, 100000, nullptr, false, "maximum EM iterations per run"},
    {"tol", ParamType::kNumber, "1e-6", 0, 1, nullptr, false,
     "EM stops when the relative log-likelihood change falls below this"},
    {"seed", ParamType::kInteger, "0", 0, kMaxSeed, nullptr, false,
     "random seed of the initialisation; 0 = the run seed"},
    {"reg_covar", ParamType::kNumber, "1e-6", 0, 1e6, nullptr, false,
     "added to every covariance diagonal and to sigma1, sigma2 (px^2)"},
    {"init", ParamType::kEnum, "\"kmeans++\"", 0, 0, "kmeans++|chunks|fcm", false,
     "initial partition: k-means++ (best SSE of kmeans_restarts), equal chunks along the principal axis, or fuzzy "
     "C-means"},
    {"n_init", ParamType::kInteger, "10", 1, 1000, nullptr, false,
     "k-means++ restarts of init kmeans++; the partition with the lowest SSE starts EM"},
    {"projection", ParamType::kEnum, "\"minima\"", 0, 0, "minima|all_roots|nearest", false,
     "which roots of the projection cubic count: distance minima (1-2), every real root (1 or 3), or the nearest"},
    {"lsfm_assignment", ParamType::kEnum, "\"soft\"", 0, 0, "soft|hard", false,
     "weights of PCA and parabola fit: posteriors, or the paper's hard argmax classes"},
    {"root_weights", ParamType::kEnum, "\"joint\"", 0, 0, "joint|per_coordinate", false,
     "root weights of the variance update: joint term, or the paper's per-coordinate densities"},
    {"curvature_test", ParamType::kEnum, "\"scale_free\"", 0, 0, "scale_free|absolute", false,
     "degenerate rule: |c| 2 sqrt(lambda_major) >= kappa_min, or |c| >= epsilon"},
    {"kappa_min", ParamType::kNumber, "0.05", 0, 100, nullptr, false,
     "scale-free curvature threshold (sagitta / half-length over +-1 sigma); larger keeps more components straight"},
    {"epsilon", ParamType::kNumber, "1e-3", 0, 100, nullptr, false,
     "absolute curvature threshold (1/px) of curvature_test absolute"},
    {"hysteresis", ParamType::kInteger, "2", 1, 100, nullptr, false,
     "consecutive M-steps the curvature test must disagree before a component changes type"},
    {"sigma_min2", ParamType::kNumber, "0.25", 1e-12, 1e6, nullptr, false,
     "floor of sigma1, sigma2 and of linear eigenvalues (px^2)"},
    {"empty_components", ParamType::kEnum, "\"reseed\"", 0, 0, "reseed|drop", false,
     "a component with weight mass < 3 or alpha < 1e-4 is re-seeded at the worst-explained sample, or dropped"},
    {"patience", ParamType::kInteger, "5", 1, 1000, nullptr, false,
     "stop after this many consecutive log-likelihood decreases (the best parameters are returned)"},
    {"prune_log", ParamType::kNumber, "20", 5, 745, nullptr, false,
     "skip a curved term whose upper bound lies this many nats below the sample's best term"},
    {"m_step_guard", ParamType::kEnum, "\"off\"", 0, 0, "off|on", false,
     "generalised-EM safeguard: a curved component keeps its previous frame and parabola (sigma1, sigma2 "
     "re-estimated) when the M-step's new ones give a lower weighted log-density"},
};

const ParamSpec kFuzzyParams[7] = {
    {"fuzzy_m", ParamType::kNumber, "1.5", 1.0001, 10, nullptr, false,
     "degree of fuzziness m (> 1); smaller is harder, m = 2 gives the EM posterior as membership"},
    {"fuzzy_exponent", ParamType::kEnum, "\"inverse\"", 0, 0, "inverse|double_inverse", false,
     "membership exponent on the dissimilarity: 1/(m-1), or 2/(m-1)"},
    {"fuzzy_dissimilarity", ParamType::kEnum, "\"probability\"", 0, 0, "probability|neg_log|distance", false,
     "d = 1/(alpha p), d = -log(alpha p), or the squared axis Mahalanobis distance"},
    {"fuzzy_schedule", ParamType::kEnum, "\"until_tol\"", 0, 0, "until_tol|fixed|only", false,
     "fuzzy phase until the relative logL change < fuzzy_switch_tol, or for fuzzy_iterations, then EM; or only fuzzy "
     "to tol"},
    {"fuzzy_switch_tol", ParamType::kNumber, "1e-3", 0, 1, nullptr, false,
     "relative logL change that ends the fuzzy phase"},
    {"fuzzy_iterations", ParamType::kInteger, "10", 0, 100000, nullptr, false,
     "length of the fuzzy phase of schedule fixed"},
    {"fuzzy_mixing", ParamType::kEnum, "\"powered\"", 0, 0, "powered|plain", false,
     "fuzzy-phase mixing weights from sum u^m, or from sum u"},
};

namespace {

template <class E, std::size_t N>
E choose(const Params& p, const char* name, const std::array<const char*, N>& names) {
  const std::string v = p.string(name);
  for (std::size_t i = 0; i < N; ++i)
    if (v == names[i]) return static_cast<E>(i);
  throw ConfigError(std::string("parameter '") + name + "': unknown value '" + v + "'");
}

}  // namespace

Options options_from_params(const Params& p, bool fuzzy, std::uint64_t run_seed) {
  Options o;
  if (!p.is_auto("components")) o.components = static_cast<int>(p.integer("components"));
  o.max_iter = static_cast<int>(p.integer("max_iter"));
  o.tol = p.number("tol");
  const auto seed = static_cast<std::uint64_t>(p.integer("seed"));
  o.seed = seed == 0 ? run_seed : seed;
  o.reg_covar = p.number("reg_covar");
  o.init = choose<Init>(p, "init", std::array{"kmeans++", "chunks", "fcm"});
  o.kmeans_restarts = static_cast<int>(p.integer("n_init"));
  o.projection = choose<curve::ProjectionRule>(p, "projection", std::array{"minima", "all_roots", "nearest"});
  o.lsfm_assignment = choose<LsfmAssignment>(p, "lsfm_assignment", std::array{"soft", "hard"});
  o.root_weights = choose<RootWeights>(p, "root_weights", std::array{"joint", "per_coordinate"});
  o.curvature_test = choose<CurvatureTest>(p, "curvature_test", std::array{"scale_free", "absolute"});
  o.kappa_min = p.number("kappa_min");
  o.epsilon = p.number("epsilon");
  o.hysteresis = static_cast<int>(p.integer("hysteresis"));
  o.sigma_min2 = p.number("sigma_min2");
  o.empty_policy = choose<EmptyPolicy>(p, "empty_components", std::array{"reseed", "drop"});
  o.patience = static_cast<int>(p.integer("patience"));
  o.prune_log = p.number("prune_log");
  o.m_step_guard = p.string("m_step_guard") == "on";
  if (fuzzy) {
    FuzzyOptions& f = o.fuzzy;
    f.enabled = true;
    f.m = p.number("fuzzy_m");
    f.exponent = choose<FuzzyExponent>(p, "fuzzy_exponent", std::array{"inverse", "double_inverse"});
    f.dissimilarity = choose<Dissimilarity>(p, "fuzzy_dissimilarity", std::array{"probability", "neg_log", "distance"});
    f.schedule = choose<FuzzySchedule>(p, "fuzzy_schedule", std::array{"until_tol", "fixed", "only"});
    f.switch_tol = p.number("fuzzy_switch_tol");
    f.iterations = static_cast<int>(p.integer("fuzzy_iterations"));
    f.mixing = choose<FuzzyMixing>(p, "fuzzy_mixing", std::array{"powered", "plain"});
  }
  if (p.integer("components_min") > p.integer("components_max"))
    throw ConfigError("parameter 'components_min' (" + std::to_string(p.integer("components_min")) +
                      ") must not exceed 'components_max' (" + std::to_string(p.integer("components_max")) + ")");
  return o;
}

PluginFit fit_with_params(const Eigen::Ref<const Eigen::MatrixXd>& X, const Params& params, bool fuzzy,
                          std::uint64_t run_seed) {
  const Options o = options_from_params(params, fuzzy, run_seed);
  if (!params.is_auto("components")) {
    Result r = fit(X, o);
    nlohmann::json d = r.details();
    return {std::move(r), std::move(d)};
  }
  check_input(X, o);
  Selection s = select_components(X, o, static_cast<int>(params.integer("components_min")),
                                  static_cast<int>(params.integer("components_max")));
  nlohmann::json d = s.details();
  return {std::move(s.best), std::move(d)};
}

}  // namespace inklearn::curved
