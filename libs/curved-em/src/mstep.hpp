#pragma once
// The M-step of the curved-axis EM engine (method.md §2.4, §2.5): included by em.cpp alone.
#include <algorithm>
#include <cmath>
#include <vector>

#include "detail.hpp"

namespace inklearn::curved::detail {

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

  // The projections in scratch_ (project_weighted), by for_weighted's index.
  auto from_scratch() const {
    return [this](Eigen::Index, std::size_t m) -> const RootSet& { return scratch_[m]; };
  }

  // The projections of component i's samples onto the curve of `axis`, from the cache.
  auto cached(const Eigen::Ref<const Eigen::MatrixXd>& X, int i, const Work& axis, ProjectionCache& cache) const {
    return [&X, i, a = &axis, &cache, this](Eigen::Index n, std::size_t) -> const RootSet& {
      const Eigen::Vector2d y = local(X, n, *a);
      return cache.get(i, n, *a, y[0], y[1], o_.projection);
    };
  }

  // The projections of component i's weighted samples onto the curve of `axis` (warm-started from
  // the cache's feet), in for_weighted order, into scratch_: one project_batch.
  void project_weighted(const Eigen::Ref<const Eigen::MatrixXd>& X, int i, const Work& axis,
                        const ProjectionCache& cache, const MStepInput& in) {
    batch_y1_.clear();
    batch_y2_.clear();
    batch_hint_.clear();
    for_weighted(in, i, X.rows(), [&](Eigen::Index n, std::size_t) {
      const Eigen::Vector2d y = local(X, n, axis);
      batch_y1_.push_back(y[0]);
      batch_y2_.push_back(y[1]);
      batch_hint_.push_back(cache.hint(i, n));
    });
    scratch_.resize(batch_y1_.size());
    project_batch(axis.c, axis.b, batch_y1_.data(), batch_y2_.data(), batch_hint_.data(), batch_y1_.size(),
                  o_.projection, scratch_.data(), batch_);
  }

  void update(const Eigen::Ref<const Eigen::MatrixXd>& X, int i, Work& k, ProjectionCache& cache,
              const MStepInput& in) {
    const Work before = k;
    Frame f;
    Parabola cb;
    if (!frame_and_parabola(X, i, k, in, f, cb)) return;  // an empty component: the caller's empty policy
    degenerate_rule(k, in, o_.curved && curvature_test(cb.c, f.lambda_major));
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
    if (!o_.m_step_guard || in.first || before.type != AxisType::kCurved) {
      project_weighted(X, i, k, cache, in);
      const AxisFit proposal = axis_fit(in, i, X.rows(), prev1, prev2, false, from_scratch());
      for_weighted(in, i, X.rows(), [&](Eigen::Index n, std::size_t m) { cache.put(i, n, k.version, scratch_[m]); });
      k.s1 = proposal.s1;
      k.s2 = proposal.s2;
      return;
    }
    guarded_variances(X, i, k, before, cache, in, prev1, prev2);
  }

  // Steps 2-4: weighted mean, covariance (one pass, sums taken about the previous T), PCA frame and
  // the parabola least squares in the new frame. False for a component without weight.
  bool frame_and_parabola(const Eigen::Ref<const Eigen::MatrixXd>& X, int i, Work& k, const MStepInput& in, Frame& f,
                          Parabola& cb) const {
    const Eigen::Index N = X.rows();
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
    if (!(w0 > 0.0)) return false;
    const double mx = sx / w0, my = sy / w0;
    k.T = Eigen::Vector2d(o0 + mx, o1 + my);
    Eigen::Matrix2d C;
    C << std::max(sxx / w0 - mx * mx, 0.0), sxy / w0 - mx * my, sxy / w0 - mx * my, std::max(syy / w0 - my * my, 0.0);
    const Eigen::Vector2d previous = k.Q.row(0).transpose();
    f = principal_frame(C, in.first ? nullptr : &previous);
    k.Q = f.rotation;
    k.lambda_major = f.lambda_major;
    ParabolaSums sums;
    for_samples(in, i, N, [&](Eigen::Index n) {
      const double w = frame_weight(in, i, n);
      if (w <= 0.0) return;
      const double d0 = X(n, 0) - k.T[0], d1 = X(n, 1) - k.T[1];
      sums.add(k.Q(0, 0) * d0 + k.Q(0, 1) * d1, k.Q(1, 0) * d0 + k.Q(1, 1) * d1, w);
    });
    cb = sums.solve();
    return true;
  }

  // §2.5: the degenerate rule with hysteresis (the first M-step takes the test's answer).
  void degenerate_rule(Work& k, const MStepInput& in, bool test_curved) const {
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
  }

  // m_step_guard (generalised EM): a CURVED component that stays CURVED keeps its previous curve,
  // with sigma1, sigma2 re-estimated on the current weights, when that scores a higher weighted
  // log-density than the proposal. The previous curve's projections are the cache entries of the
  // E-step; the proposal's go to scratch_ (warm-started from them) and into the cache only if the
  // proposal is kept.
  void guarded_variances(const Eigen::Ref<const Eigen::MatrixXd>& X, int i, Work& k, const Work& before,
                         ProjectionCache& cache, const MStepInput& in, double prev1, double prev2) {
    const Eigen::Index N = X.rows();
    const AxisFit kept = axis_fit(in, i, N, prev1, prev2, true, cached(X, i, before, cache));
    project_weighted(X, i, k, cache, in);
    const AxisFit proposal = axis_fit(in, i, N, prev1, prev2, true, from_scratch());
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
  std::vector<RootSet> scratch_;  // the new curve's projections (project_weighted) until they go to the cache
  std::vector<double> batch_y1_, batch_y2_, batch_hint_;
  BatchScratch batch_;
  std::uint32_t versions_ = 0;
  int guard_kept_ = 0;
};

}  // namespace inklearn::curved::detail
