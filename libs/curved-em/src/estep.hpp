#pragma once
// The pruned E-step of the curved-axis EM engine (method.md §2.3): included by em.cpp alone.
#include <algorithm>
#include <cmath>
#include <vector>

#include "detail.hpp"

namespace inklearn::curved::detail {

/// Evaluates log(alpha_i p_i(x_n)) for all pairs with pruning; fills lw (K x N, -inf = pruned),
/// the posteriors (K x N; 0 below e^-prune of the sample's best term), their active sets and
/// log p(x_n); returns the log-likelihood. First, per component over all samples (estep_terms,
/// vectorised): a LINEAR component's log term, a CURVED one's local coordinates and an upper
/// bound of its log term (docs/curved-mixtures.md). Then per sample: the CURVED terms in the
/// order of their bounds, each evaluated exactly (a projection) unless its bound is already
/// e^-prune below the best term so far.
class EStep {
 public:
  EStep(curve::ProjectionRule rule, double prune) : rule_(rule), prune_(prune), log_roots_(std::log(max_roots(rule))) {}

  double run(const Eigen::Ref<const Eigen::MatrixXd>& X, const std::vector<Work>& comps, ProjectionCache& cache,
             Eigen::MatrixXd& lw, Eigen::MatrixXd& post, Eigen::VectorXd& logp, ActiveSets& active) {
    const int K = static_cast<int>(comps.size());
    const Eigen::Index N = X.rows();
    const auto KN = static_cast<std::size_t>(K) * static_cast<std::size_t>(N);
    lw.resize(K, N);
    post.resize(K, N);
    active.resize(static_cast<std::size_t>(K));
    for (auto& a : active) a.clear();
    logp.resize(N);
    term_.resize(KN);
    y1_.resize(KN);
    y2_.resize(KN);
    const double *x0 = X.data(), *x1 = X.data() + X.outerStride();  // columns with inner stride 1
    for (int i = 0; i < K; ++i) {
      const std::size_t at = static_cast<std::size_t>(i) * static_cast<std::size_t>(N);
      estep_terms(x0, x1, N, comps[static_cast<std::size_t>(i)], log_roots_, &term_[at], &y1_[at], &y2_[at]);
    }
    const auto slot = [N](int i, Eigen::Index n) {
      return static_cast<std::size_t>(i) * static_cast<std::size_t>(N) + static_cast<std::size_t>(n);
    };
    double total = 0.0;
    for (Eigen::Index n = 0; n < N; ++n) {
      double best = kNegInf;
      int first = -1;  // the CURVED component of the highest bound (the lowest index among equals)
      for (int i = 0; i < K; ++i) {
        const double t = term_[slot(i, n)];
        if (comps[static_cast<std::size_t>(i)].type == AxisType::kLinear) {
          lw(i, n) = t;
          best = std::max(best, t);
        } else if (first < 0 || t > term_[slot(first, n)]) {
          first = i;
        }
      }
      if (first >= 0) {
        lw(first, n) = term_[slot(first, n)] < best - prune_ ? kNegInf : exact(first, n, comps, cache, slot(first, n));
        best = std::max(best, lw(first, n));
        for (int i = 0; i < K; ++i) {
          if (i == first || comps[static_cast<std::size_t>(i)].type == AxisType::kLinear) continue;
          const std::size_t at = slot(i, n);
          if (term_[at] < best - prune_) {
            lw(i, n) = kNegInf;
            continue;
          }
          lw(i, n) = exact(i, n, comps, cache, at);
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
  double exact(int i, Eigen::Index n, const std::vector<Work>& comps, ProjectionCache& cache, std::size_t at) {
    const Work& k = comps[static_cast<std::size_t>(i)];
    return k.log_norm + log_kernel(cache.get(i, n, k, y1_[at], y2_[at], rule_), k.inv_s1, k.inv_s2);
  }

  curve::ProjectionRule rule_;
  double prune_;
  double log_roots_;
  std::vector<double> term_, y1_, y2_;  // per component (K rows of N): estep_terms' output
};

}  // namespace inklearn::curved::detail
