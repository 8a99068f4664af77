#pragma once
/// \file em.hpp
/// Expectation-maximisation for a full-covariance Gaussian mixture. Private to the gmm plugin:
/// included once, by gmm.cpp, so everything here has internal linkage.
///
/// Layout and arithmetic (per pass over the data, N samples, D dimensions, K components):
/// - Samples stay where the caller has them (N x D, column-major: each coordinate contiguous).
/// - Data are processed in blocks of kBlock samples that stay in L1/L2 (the kernels of
///   kernels.hpp, vectorised at the CPU's width). For each component the block is whitened by
///   forward substitution with the Cholesky factor L of its covariance, y = L^-1 (x - mu), one
///   vector operation per (row, column) pair of L, so the Mahalanobis term is |y|^2. The
///   log-sum-exp over components and the responsibilities follow on the block.
/// - The M-step statistics are accumulated in the same pass, in each component's whitened frame:
///   n_k = sum r, s_k = sum r y, S_k = sum r y y^T. With m = s_k / n_k the new parameters are
///   mu' = mu + L m and Sigma' = L (S_k / n_k - m m^T) L^T + reg_covar I. The centred statistics
///   avoid the cancellation of sum r x x^T - n mu mu^T, and no per-sample storage is needed.
/// So one EM iteration is one pass: per sample about (D^2 + 3 D + 6) K flops and K exponentials
/// for the E-step with its log-sum-exp, (D^2 + 3 D + 1) K flops for the statistics, no allocation.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/progress.hpp"
#include "kernels.hpp"

namespace inklearn::gmm_plugin {
namespace {

/// Sample matrix as handed to a mixture plugin: N x D, column-major, inner stride 1.
using Samples = Eigen::Ref<const Eigen::MatrixXd>;

constexpr double kLog2Pi = 1.8378770664093454836;
/// A component is empty when its weight (n_k / N) is at most this: nothing left to estimate.
constexpr double kEmptyWeight = 10.0 * std::numeric_limits<double>::epsilon();
/// A covariance is numerically singular when a squared Cholesky pivot falls below this fraction
/// of its largest variance (condition number above ~1e14: double precision cannot whiten with it).
constexpr double kMinPivotRatio = 1e-14;

/// One Gaussian component: weight, mean (D) and covariance (D x D, reg_covar included).
struct Gaussian {
  double weight = 0.0;
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
};

/// What the E-step needs of one component: its Cholesky factor and log normaliser.
struct Factor {
  Eigen::MatrixXd chol;      ///< lower Cholesky factor L of the covariance
  Eigen::MatrixXd sub;       ///< sub(j, i) = L(j, i) / L(j, j) for i < j (forward substitution)
  Eigen::VectorXd inv_diag;  ///< 1 / L(j, j)
  Eigen::VectorXd mean;
  double log_norm = 0.0;  ///< log w - (D log 2 pi + log det Sigma) / 2 (-inf when w = 0)
};

/// Factorises `g` into `f`. \return false when the covariance is not finite or numerically
/// singular (see kMinPivotRatio).
bool factorise(const Gaussian& g, Factor& f) {
  if (!g.cov.allFinite() || !g.mean.allFinite()) return false;
  Eigen::LLT<Eigen::MatrixXd> llt(g.cov);
  if (llt.info() != Eigen::Success) return false;
  f.chol = llt.matrixL();
  const Eigen::VectorXd pivots = f.chol.diagonal();
  const double largest = g.cov.diagonal().maxCoeff();
  if (!pivots.allFinite() || !((pivots.array().square() > kMinPivotRatio * largest).all())) return false;
  const Eigen::Index d = g.mean.size();
  f.inv_diag = pivots.cwiseInverse();
  f.sub = Eigen::MatrixXd::Zero(d, d);
  for (Eigen::Index j = 0; j < d; ++j)
    for (Eigen::Index i = 0; i < j; ++i) f.sub(j, i) = f.chol(j, i) * f.inv_diag[j];
  f.mean = g.mean;
  const double log_det = 2.0 * pivots.array().log().sum();
  const double log_w = g.weight > 0.0 ? std::log(g.weight) : -std::numeric_limits<double>::infinity();
  f.log_norm = log_w - 0.5 * (static_cast<double>(d) * kLog2Pi + log_det);
  return true;
}

/// Settings of one EM run.
struct EmOptions {
  int max_iter = 300;       ///< EM passes (M-steps) at most (0: only evaluate the start)
  double tol = 1e-6;        ///< stop when one EM step changes L by less than tol |L|
  double reg_covar = 1e-6;  ///< added to every covariance diagonal
  bool squarem = false;     ///< extrapolate every two EM steps (SQUAREM; see Em::run_squarem)
};

/// The result of one EM run.
struct EmOutcome {
  std::vector<Gaussian> best;  ///< parameters with the highest log-likelihood seen
  double best_log_likelihood = 0.0;
  double initial_log_likelihood = 0.0;  ///< of the start (after any re-seeding of it)
  std::vector<double> trace;            ///< log-likelihood after each M-step
  int iterations = 0;                   ///< M-steps whose result was evaluated
  bool converged = false;
  int reseeded = 0;  ///< components re-seeded (empty or singular), in all
};

/// EM over one sample matrix. Buffers are allocated once, in the constructor.
class Em {
 public:
  Em(const Samples& x, int components, double reg_covar)
      : x_(x),
        n_(x.rows()),
        d_(x.cols()),
        k_(components),
        reg_covar_(reg_covar),
        factors_(static_cast<std::size_t>(components)),
        views_(static_cast<std::size_t>(components)),
        y_(kBlock * d_ * k_),
        lp_(kBlock * k_),
        top_(kBlock),
        sum_(kBlock),
        count_(k_),
        first_(d_, k_),
        second_(d_, d_ * k_) {}

  /// Runs EM from `theta` (the K starting components) with the given options.
  /// \throws DataError when a degenerate component cannot be re-seeded (samples spanning fewer
  /// than D dimensions with reg_covar = 0).
  EmOutcome run(std::vector<Gaussian> theta, const EmOptions& options, const RunContext& ctx) {
    if (options.squarem) return run_squarem(std::move(theta), options, ctx);
    EmOutcome out;
    bool reseeded = prepare(theta, out.reseeded);
    double previous = 0.0;
    for (int t = 0;; ++t) {
      const bool last = t == options.max_iter;
      const double loglik = evaluate(t, theta, options, ctx, out);
      if (t > 0 && !reseeded && std::abs(loglik - previous) < options.tol * std::abs(previous)) {
        out.converged = true;
        break;
      }
      if (last) break;
      previous = loglik;
      m_step(theta);
      reseeded = prepare(theta, out.reseeded);
    }
    return out;
  }

  /// EM accelerated by SQUAREM (Varadhan and Roland 2008, scheme S3; docs in ../README.md): from
  /// theta_0, two EM steps give theta_1 and theta_2; with r = theta_1 - theta_0,
  /// v = theta_2 - 2 theta_1 + theta_0 and alpha = -min(|r| / |v|, kMaxSquaremStep) (at most -1),
  /// the next point is theta_0 - 2 alpha r + alpha^2 v (alpha = -1 is theta_2 itself). It replaces
  /// theta_2 when it is a valid mixture (weights above empty, covariances positive definite) whose
  /// log-likelihood is at least L(theta_1); otherwise theta_2 is used. Every pass counts as an
  /// iteration against max_iter. The stopping test is plain EM's, applied only to pairs of
  /// log-likelihoods joined by one plain EM step (theta_0 -> theta_1, and theta' -> the next
  /// theta_0), so the fit stops where one EM step no longer changes L by tol |L|: the same fixed
  /// point as plain EM, reached in fewer passes.
  EmOutcome run_squarem(std::vector<Gaussian> theta, const EmOptions& options, const RunContext& ctx) {
    EmOutcome out;
    int t = 0;
    bool reseeded = prepare(theta, out.reseeded);
    // Evaluates the prepared `at` as pass t (then t + 1). \return true when the budget is spent.
    auto step = [&](const std::vector<Gaussian>& at, double& loglik) {
      const bool last = t == options.max_iter;
      loglik = evaluate(t++, at, options, ctx, out);
      return last;
    };
    auto converged = [&](double before, double after) {
      return std::abs(after - before) < options.tol * std::abs(before);
    };
    double l0 = 0.0;
    if (step(theta, l0)) return out;
    for (;;) {
      const std::vector<Gaussian> theta0 = theta;
      m_step(theta);  // theta_1
      const bool reseeded1 = prepare(theta, out.reseeded);
      double l1 = 0.0;
      const bool last1 = step(theta, l1);
      if (!reseeded && !reseeded1 && converged(l0, l1)) {
        out.converged = true;
        break;
      }
      if (last1) break;
      const std::vector<Gaussian> theta1 = theta;
      m_step(theta);  // theta_2
      double next_l = 0.0;
      std::vector<Gaussian> jump;
      if (!reseeded1 && extrapolate(theta0, theta1, theta, jump) && factorise_each(jump).empty()) {
        const bool last = step(jump, next_l);
        if (next_l >= l1 || last) {
          theta = std::move(jump);
          l0 = next_l;
          reseeded = false;
          if (last) break;
          continue;
        }
      }
      reseeded = prepare(theta, out.reseeded);  // the plain step theta_2
      const bool last = step(theta, next_l);
      if (!reseeded && converged(l1, next_l)) {
        out.converged = true;
        break;
      }
      if (last) break;
      l0 = next_l;
    }
    return out;
  }

 private:
  /// Pass number t over the data with the prepared factors of `at` (M-step statistics unless t is
  /// the last pass max_iter allows), recorded in `out`: the start's log-likelihood (t = 0) or the
  /// trace, the best parameters seen, progress. \return the log-likelihood L(at).
  double evaluate(int t, const std::vector<Gaussian>& at, const EmOptions& options, const RunContext& ctx,
                  EmOutcome& out) {
    const double loglik = pass(t != options.max_iter, nullptr);
    if (!std::isfinite(loglik))
      throw AlgorithmError("gmm: the log-likelihood became non-finite at iteration " + std::to_string(t));
    if (t == 0) {
      out.initial_log_likelihood = loglik;
    } else {
      out.trace.push_back(loglik);
      out.iterations = t;
    }
    if (t == 0 || loglik > out.best_log_likelihood) {
      out.best = at;
      out.best_log_likelihood = loglik;
    }
    if (ctx.progress != nullptr)
      ctx.report("em", options.max_iter > 0 ? static_cast<double>(t) / options.max_iter : 1.0,
                 "iter " + std::to_string(t) + " logL " + std::to_string(loglik));
    return loglik;
  }

  /// Largest SQUAREM step length |alpha| (guards against a vanishing second difference).
  static constexpr double kMaxSquaremStep = 64.0;

  /// The SQUAREM point from theta_0, theta_1 = EM(theta_0) and theta_2 = EM(theta_1) into `jump`.
  /// \return false when the step is the plain one (theta_2) or the point is not a mixture (a weight
  /// at or below empty; covariances are checked when the point is factorised).
  bool extrapolate(const std::vector<Gaussian>& theta0, const std::vector<Gaussian>& theta1,
                   const std::vector<Gaussian>& theta2, std::vector<Gaussian>& jump) const {
    double r2 = 0.0, v2 = 0.0;
    for (int k = 0; k < k_; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const Gaussian &a = theta0[i], &b = theta1[i], &c = theta2[i];
      r2 += squared(b.weight - a.weight) + squared(b.mean - a.mean) + squared(b.cov - a.cov);
      v2 += squared(c.weight - 2.0 * b.weight + a.weight) + squared(c.mean - 2.0 * b.mean + a.mean) +
            squared(c.cov - 2.0 * b.cov + a.cov);
    }
    if (!(v2 > 0.0) || !std::isfinite(r2)) return false;
    const double alpha = -std::min(std::sqrt(r2 / v2), kMaxSquaremStep);
    if (alpha > -1.0) return false;
    const double two_a = 2.0 * alpha, a2 = alpha * alpha;
    // theta_0 - 2 alpha r + alpha^2 v, for a weight, a mean or a covariance.
    const auto point = [&](const auto& x0, const auto& x1, const auto& x2) {
      return x0 - two_a * (x1 - x0) + a2 * (x2 - 2.0 * x1 + x0);
    };
    jump.resize(static_cast<std::size_t>(k_));
    double total = 0.0;
    for (int k = 0; k < k_; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const Gaussian &a = theta0[i], &b = theta1[i], &c = theta2[i];
      Gaussian& g = jump[i];
      g.weight = point(a.weight, b.weight, c.weight);
      if (!(g.weight > kEmptyWeight)) return false;
      total += g.weight;
      g.mean = point(a.mean, b.mean, c.mean);
      g.cov = point(a.cov, b.cov, c.cov);
      g.cov = 0.5 * (g.cov + g.cov.transpose());
    }
    for (Gaussian& g : jump) g.weight /= total;
    return true;
  }

  static double squared(double x) { return x * x; }
  template <class Derived>
  static double squared(const Eigen::MatrixBase<Derived>& m) {
    return m.squaredNorm();
  }

  /// Factorises every component of `theta` into the factors, without re-seeding.
  /// \return the indices of the empty or singular components.
  std::vector<int> factorise_each(const std::vector<Gaussian>& theta) {
    std::vector<int> degenerate;
    for (int k = 0; k < k_; ++k) {
      const Gaussian& g = theta[static_cast<std::size_t>(k)];
      if (!(g.weight > kEmptyWeight) || !factorise(g, factors_[static_cast<std::size_t>(k)])) degenerate.push_back(k);
    }
    return degenerate;
  }

  /// Factorises every component of `theta`; empty or singular ones are re-seeded first.
  /// \return true when some component was re-seeded. \param count incremented per re-seed.
  bool prepare(std::vector<Gaussian>& theta, int& count) {
    const std::vector<int> degenerate = factorise_each(theta);
    if (degenerate.empty()) return false;
    reseed(theta, degenerate);
    count += static_cast<int>(degenerate.size());
    return true;
  }

  /// Re-seeding policy for empty or singular components: each one (in index order) is moved to
  /// the sample worst explained by the components kept so far (lowest log p(x_n); when none is
  /// kept, by a Gaussian with the data's own mean and covariance), with weight 1/K and the
  /// weight-averaged covariance of the kept components (or the data covariance + reg_covar I).
  /// The kept weights are scaled so that all weights sum to 1. The log-likelihood may drop at
  /// such an iteration; EM resumes from there.
  void reseed(std::vector<Gaussian>& theta, const std::vector<int>& degenerate) {
    std::vector<bool> kept(static_cast<std::size_t>(k_), true);
    for (int k : degenerate) kept[static_cast<std::size_t>(k)] = false;
    double kept_weight = 0.0;
    Eigen::MatrixXd pooled = Eigen::MatrixXd::Zero(d_, d_);
    for (int k = 0; k < k_; ++k) {
      const Gaussian& g = theta[static_cast<std::size_t>(k)];
      if (!kept[static_cast<std::size_t>(k)]) continue;
      kept_weight += g.weight;
      pooled += g.weight * g.cov;
    }
    Gaussian base;
    if (kept_weight > 0.0) {
      base.cov = pooled / kept_weight;
    } else {
      base.mean = x_.colwise().mean().transpose();
      base.cov = (x_.rowwise() - base.mean.transpose()).transpose() * (x_.rowwise() - base.mean.transpose()) /
                 static_cast<double>(n_);
      base.cov.diagonal().array() += reg_covar_;
    }
    base.cov = 0.5 * (base.cov + base.cov.transpose());
    base.weight = 1.0;
    if (base.mean.size() == 0) base.mean = Eigen::VectorXd::Zero(d_);
    Factor base_factor;
    if (!factorise(base, base_factor))
      throw DataError("gmm: the samples span fewer than " + std::to_string(d_) +
                      " dimensions (identical or collinear points) and their covariance is singular; set reg_covar > 0 "
                      "(e.g. 1e-6) so that every covariance stays positive definite");
    const double share = 1.0 / static_cast<double>(k_);
    const double kept_scale =
        kept_weight > 0.0 ? (1.0 - share * static_cast<double>(degenerate.size())) / kept_weight : 0.0;
    for (int k = 0; k < k_; ++k) {
      if (!kept[static_cast<std::size_t>(k)]) continue;
      theta[static_cast<std::size_t>(k)].weight *= kept_scale;
      factorise(theta[static_cast<std::size_t>(k)], factors_[static_cast<std::size_t>(k)]);
    }
    Eigen::VectorXd logp(n_);
    const bool none_kept = kept_weight <= 0.0;
    for (std::size_t idx = 0; idx < degenerate.size(); ++idx) {
      // Components not placed yet take no part: a copy of the base factor with weight 0.
      for (std::size_t later = idx; later < degenerate.size(); ++later) {
        Factor& f = factors_[static_cast<std::size_t>(degenerate[later])];
        f = base_factor;
        f.log_norm = -std::numeric_limits<double>::infinity();
      }
      if (none_kept && idx == 0) factors_[static_cast<std::size_t>(degenerate[0])] = base_factor;
      pass(false, logp.data());
      Eigen::Index worst = 0;
      logp.minCoeff(&worst);
      Gaussian& g = theta[static_cast<std::size_t>(degenerate[idx])];
      g.weight = share;
      g.mean = x_.row(worst).transpose();
      g.cov = base.cov;
      factorise(g, factors_[static_cast<std::size_t>(degenerate[idx])]);
    }
  }

  /// One pass over the data with the current factors: returns sum_n log p(x_n); stores the
  /// per-sample values into `per_sample` (length N) when given; accumulates the M-step
  /// statistics when `accumulate`. Buffers: (D + 1) K kBlock doubles, e.g. 64 KiB for D = 3,
  /// K = 8.
  double pass(bool accumulate, double* per_sample) {
    if (accumulate) {
      count_.setZero();
      first_.setZero();
      second_.setZero();
    }
    for (int k = 0; k < k_; ++k) {
      const Factor& f = factors_[static_cast<std::size_t>(k)];
      views_[static_cast<std::size_t>(k)] = {f.mean.data(), f.inv_diag.data(), f.sub.data(), f.log_norm};
    }
    Block block{nullptr, x_.outerStride(), 0, static_cast<int>(d_), k_, views_.data(),
                y_.data(), lp_.data(), top_.data(), sum_.data()};
    double total = 0.0;
    for (Eigen::Index start = 0; start < n_; start += kBlock) {
      block.x = x_.data() + start;
      block.len = std::min<Eigen::Index>(kBlock, n_ - start);
      total += estep_block(block, per_sample != nullptr ? per_sample + start : nullptr);
      if (accumulate) accumulate_block(block, count_.data(), first_.data(), second_.data());
    }
    return total;
  }

  /// New parameters from the statistics of the last accumulating pass (whitened frame of the
  /// factors that pass used). Empty components keep their old mean and covariance here; prepare()
  /// re-seeds them.
  void m_step(std::vector<Gaussian>& theta) {
    const double total = count_.sum();
    for (int k = 0; k < k_; ++k) {
      Gaussian& g = theta[static_cast<std::size_t>(k)];
      const double nk = count_[k];
      g.weight = nk / total;
      if (!(g.weight > kEmptyWeight)) continue;
      const Factor& f = factors_[static_cast<std::size_t>(k)];
      const Eigen::VectorXd shift = first_.col(k) / nk;
      Eigen::MatrixXd centred = second_.middleCols(k * d_, d_).selfadjointView<Eigen::Upper>();
      centred = centred / nk - shift * shift.transpose();
      g.mean = f.mean + f.chol * shift;
      g.cov = f.chol * centred * f.chol.transpose();
      g.cov = 0.5 * (g.cov + g.cov.transpose());
      g.cov.diagonal().array() += reg_covar_;
    }
  }

  const Samples& x_;
  Eigen::Index n_, d_;
  int k_;
  double reg_covar_;
  std::vector<Factor> factors_;
  std::vector<ComponentFactor> views_;  ///< the kernels' view of factors_, refreshed per pass
  Eigen::VectorXd y_, lp_, top_, sum_;
  Eigen::VectorXd count_;
  Eigen::MatrixXd first_;
  Eigen::MatrixXd second_;  ///< D x (K D): component k's sum r y y^T (upper triangle) in columns k D ..
};

}  // namespace
}  // namespace inklearn::gmm_plugin
