#pragma once
// The pruned E-step of the curved-axis EM engine (method.md §2.3): included by em.cpp alone.
#include <algorithm>
#include <cmath>
#include <vector>

#include "detail.hpp"

namespace inklearn::curved::detail {

/// Evaluates log(alpha_i p_i(x_n)) for all pairs with pruning; fills lw (K x N, -inf = pruned; when
/// given: the fuzzy phase's input),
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
             Eigen::MatrixXd* lw, Eigen::MatrixXd& post, Eigen::VectorXd& logp, ActiveSets& active) {
    const int K = static_cast<int>(comps.size());
    const Eigen::Index N = X.rows();
    const auto KN = static_cast<std::size_t>(K) * static_cast<std::size_t>(N);
    if (lw != nullptr) lw->resize(K, N);
    post.resize(K, N);
    active.resize(static_cast<std::size_t>(K));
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
    // The exact terms of the pairs whose projection is cached, per component at once.
    cached_.resize(KN);
    for (int i = 0; i < K; ++i) {
      const Work& k = comps[static_cast<std::size_t>(i)];
      if (k.type == AxisType::kCurved) cached_log_terms(cache.roots(i), cache.stamps(i), N, k, &cached_[slot(i, 0)]);
    }
    // Per sample: the log terms (into lwc_, laid out as term_) and the best of them. The LINEAR
    // terms and the CURVED component of the highest bound (the lowest index among equals) first,
    // per component over all samples (estep_order); then the CURVED terms sample by sample.
    lwc_.resize(KN);
    best_.resize(static_cast<std::size_t>(N));
    first_.resize(static_cast<std::size_t>(N));
    first_term_.resize(static_cast<std::size_t>(N));
    curved_.clear();
    for (int i = 0; i < K; ++i) {
      const bool curved = comps[static_cast<std::size_t>(i)].type == AxisType::kCurved;
      if (curved) curved_.push_back(i);
      estep_order(&term_[slot(i, 0)], i, curved, N, &lwc_[slot(i, 0)], best_.data(), first_.data(), first_term_.data());
    }
    if (!curved_.empty())
      for (Eigen::Index n = 0; n < N; ++n) {
        const auto u = static_cast<std::size_t>(n);
        double best = best_[u];
        const int first = static_cast<int>(first_[u]);
        const std::size_t at = slot(first, n);
        lwc_[at] = term_[at] < best - prune_ ? kNegInf : exact(first, n, comps, cache, at);
        best = std::max(best, lwc_[at]);
        for (const int i : curved_) {
          if (i == first) continue;
          const std::size_t a = slot(i, n);
          lwc_[a] = term_[a] < best - prune_ ? kNegInf : exact(i, n, comps, cache, a);
          best = std::max(best, lwc_[a]);
        }
        best_[u] = best;
      }
    // e^(lw - best) of every term not pruned, and their sums per sample, over all samples at once.
    exp_.resize(KN);
    sum_.resize(static_cast<std::size_t>(N));
    log_sum_.resize(static_cast<std::size_t>(N));
    estep_exponentials(lwc_.data(), K, N, best_.data(), prune_, exp_.data(), sum_.data(), log_sum_.data());
    // Per component: the log terms and posteriors into lw and post (estep_outputs), and the
    // samples whose term is not pruned, in sample order (each written, kept when active: no branch).
    inv_sum_.resize(static_cast<std::size_t>(N));
    for (Eigen::Index n = 0; n < N; ++n)
      inv_sum_[static_cast<std::size_t>(n)] = 1.0 / sum_[static_cast<std::size_t>(n)];
    index_.resize(static_cast<std::size_t>(N));
    for (int i = 0; i < K; ++i) {
      estep_outputs(&lwc_[slot(i, 0)], &exp_[slot(i, 0)], inv_sum_.data(), K, N,
                    lw != nullptr ? lw->data() + i : nullptr, post.data() + i);
      const double* l = &lwc_[slot(i, 0)];
      Eigen::Index* index = index_.data();
      std::size_t m = 0;
      for (Eigen::Index n = 0; n < N; ++n) {
        index[m] = n;
        m += l[n] < best_[static_cast<std::size_t>(n)] - prune_ ? 0 : 1;
      }
      active[static_cast<std::size_t>(i)].assign(index_.begin(), index_.begin() + static_cast<std::ptrdiff_t>(m));
    }
    double total = 0.0;
    for (Eigen::Index n = 0; n < N; ++n) {
      const auto u = static_cast<std::size_t>(n);
      logp[n] = best_[u] + log_sum_[u];  // log 1 = 0: the best term alone is exact
      total += logp[n];
    }
    return total;
  }

 private:
  double exact(int i, Eigen::Index n, const std::vector<Work>& comps, ProjectionCache& cache, std::size_t at) {
    if (!std::isnan(cached_[at])) return cached_[at];
    const Work& k = comps[static_cast<std::size_t>(i)];
    return k.log_norm + log_kernel(cache.get(i, n, k, y1_[at], y2_[at], rule_), k.inv_s1, k.inv_s2);
  }

  curve::ProjectionRule rule_;
  double prune_;
  double log_roots_;
  std::vector<double> term_, y1_, y2_;  // per component (K rows of N): estep_terms' output
  std::vector<double> cached_;          // per component (K rows of N): cached_log_terms
  std::vector<double> lwc_, exp_;       // per component (K rows of N): the log terms, their exponentials
  // Per sample: the best log term, the sum of the exponentials, its log and its inverse.
  std::vector<double> best_, sum_, log_sum_, inv_sum_;
  std::vector<double> first_, first_term_;  // per sample: estep_order's CURVED component and its bound
  std::vector<int> curved_;                 // the CURVED components, in index order
  std::vector<Eigen::Index> index_;         // the active samples of one component
};

}  // namespace inklearn::curved::detail
