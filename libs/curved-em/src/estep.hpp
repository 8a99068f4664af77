#pragma once
// The pruned E-step of the curved-axis EM engine (method.md §2.3): included by em.cpp alone.
#include <algorithm>
#include <cmath>
#include <vector>

#include "detail.hpp"

namespace inklearn::curved::detail {

// Upper bound of log(alpha p) of a CURVED component at local point y (see docs/curved-mixtures.md):
// every root has |l1| >= |z| and l2^2 = (y1 - z)^2 + (y2 - b - c z^2)^2, so its exponent is at
// least max(y1^2 / (S1 + S2), min_{u >= 0} u / S1 + (e0 - c u)^2 / S2) with e0 = y2 - b.
inline double curved_bound(const Work& k, double y1, double y2, double log_roots) {
  const double a = y1 * y1 / k.bound_s;
  const double e0 = y2 - k.b;
  double h = e0 * e0 * k.inv_s2;
  if (k.c != 0.0) {
    const double u = (e0 - k.bound_shift) / k.c;
    if (u > 0.0) {
      const double r = e0 - k.c * u;
      h = u * k.inv_s1 + r * r * k.inv_s2;
    }
  }
  return k.log_norm + log_roots - 0.5 * std::max(a, h);
}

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
        // exp(0) = 1 exactly: the best term needs no call, and neither does log(s) when it is alone.
        const double e = lw(i, n) == best ? 1.0 : std::exp(lw(i, n) - best);
        post(i, n) = e;
        s += e;
        active[static_cast<std::size_t>(i)].push_back(n);
      }
      if (s != 1.0) {  // s = 1: the best term alone, already exactly 1
        const double inv = 1.0 / s;
        for (int i = 0; i < K; ++i) post(i, n) *= inv;
      }
      logp[n] = s == 1.0 ? best : best + std::log(s);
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

}  // namespace inklearn::curved::detail
