#pragma once
/// \file kmeans.hpp
/// k-means initialisation of the gmm plugin (private: included once, by gmm.cpp). Seeding is
/// greedy k-means++ (Arthur & Vassilvitskii 2007, with 2 + ln K candidates per centre as in
/// scikit-learn) or K distinct samples drawn uniformly; Lloyd iterations follow; the run with the
/// lowest sum of squared distances (SSE) of `n_init` restarts is kept. Its hard labels give the
/// starting Gaussians.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <Eigen/Core>

#include "em.hpp"
#include "inklearn/core/rng.hpp"
#include "kernels.hpp"

namespace inklearn::gmm_plugin {
namespace {

/// How the k-means centres are seeded.
enum class Seeding { kKMeansPlusPlus, kRandom };

/// A k-means partition.
struct Clustering {
  Eigen::MatrixXd centres;  ///< D x K, one centre per column
  std::vector<int> labels;  ///< per sample, the index of its nearest centre
  double sse = 0.0;         ///< sum of squared distances to the nearest centre
};

/// Squared distances of every sample to `centre`, written to `out` (length N; kernels.hpp).
void squared_distances(const Samples& x, const Eigen::VectorXd& centre, Eigen::ArrayXd& out) {
  out.resize(x.rows());
  gmm_plugin::squared_distances(x.data(), x.outerStride(), x.rows(), static_cast<int>(x.cols()), centre.data(),
                                out.data());
}

/// Greedy k-means++: each new centre is the best (lowest resulting SSE) of 2 + ln K samples drawn
/// with probability proportional to the squared distance to the nearest centre so far. When every
/// sample already coincides with a centre, candidates are drawn uniformly.
Eigen::MatrixXd seed_kmeans_plus_plus(const Samples& x, int k, Rng& rng) {
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd centres(x.cols(), k);
  centres.col(0) = x.row(static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(n)))).transpose();
  Eigen::ArrayXd closest(n), candidate(n), best_candidate(n);
  squared_distances(x, centres.col(0), closest);
  std::vector<double> cumulative(static_cast<std::size_t>(n));
  const int trials = 2 + static_cast<int>(std::log(static_cast<double>(k)));
  for (int c = 1; c < k; ++c) {
    std::partial_sum(closest.data(), closest.data() + n, cumulative.begin());
    const double potential = cumulative.back();
    double best_potential = std::numeric_limits<double>::infinity();
    Eigen::Index best_index = 0;
    for (int t = 0; t < trials; ++t) {
      Eigen::Index index;
      if (potential > 0.0) {
        const double target = rng.uniform() * potential;
        index = std::upper_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin();
        index = std::min(index, n - 1);
      } else {
        index = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(n)));
      }
      squared_distances(x, x.row(index).transpose(), candidate);
      candidate = candidate.min(closest);
      const double cand_potential = candidate.sum();
      if (cand_potential < best_potential) {
        best_potential = cand_potential;
        best_index = index;
        best_candidate.swap(candidate);
      }
    }
    centres.col(c) = x.row(best_index).transpose();
    closest.swap(best_candidate);
  }
  return centres;
}

/// K distinct samples drawn uniformly (partial Fisher-Yates shuffle).
Eigen::MatrixXd seed_random(const Samples& x, int k, Rng& rng) {
  const Eigen::Index n = x.rows();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  Eigen::MatrixXd centres(x.cols(), k);
  for (int c = 0; c < k; ++c) {
    const auto pick = static_cast<std::size_t>(c) + rng.below(static_cast<std::uint64_t>(n - c));
    std::swap(order[static_cast<std::size_t>(c)], order[pick]);
    centres.col(c) = x.row(order[static_cast<std::size_t>(c)]).transpose();
  }
  return centres;
}

/// Assigns every sample to its nearest centre (ties: the lowest index; kernels.hpp). Fills
/// `labels` and `distance` (squared distance to the nearest centre) and returns how many labels
/// changed.
Eigen::Index assign(const Samples& x, const Eigen::MatrixXd& centres, std::vector<int>& labels,
                    Eigen::ArrayXd& distance) {
  const Eigen::Index n = x.rows(), k = centres.cols();
  Eigen::ArrayXd dist(kBlock), which(kBlock);
  Eigen::Index changed = 0;
  for (Eigen::Index start = 0; start < n; start += kBlock) {
    const Eigen::Index len = std::min(kBlock, n - start);
    nearest_centres(x.data() + start, x.outerStride(), len, static_cast<int>(x.cols()), centres.data(),
                    static_cast<int>(k), dist.data(), distance.data() + start, which.data());
    for (Eigen::Index b = 0; b < len; ++b) {
      int& label = labels[static_cast<std::size_t>(start + b)];
      const int best = static_cast<int>(which[b]);
      changed += label != best;
      label = best;
    }
  }
  return changed;
}

/// Sums of coordinate j over the samples [begin, end), all labelled `label`, added in index
/// order to sums(j, label) for j < D (D known at compile time: the D running sums are independent
/// chains of additions in registers).
template <int D>
void add_run(const Samples& x, Eigen::Index begin, Eigen::Index end, int label, Eigen::MatrixXd& sums) {
  double running[D];
  for (int j = 0; j < D; ++j) running[j] = sums(j, label);
  for (Eigen::Index i = begin; i < end; ++i)
    for (int j = 0; j < D; ++j) running[j] += x(i, j);
  for (int j = 0; j < D; ++j) sums(j, label) = running[j];
}

/// Per-cluster coordinate sums (D x K) and sizes of a labelling. Each sum adds its samples in
/// index order; a run of equal labels (samples along a stroke) keeps its running sums in
/// registers instead of storing and reloading them per sample (the same additions).
void cluster_sums(const Samples& x, const std::vector<int>& labels, Eigen::MatrixXd& sums, Eigen::VectorXd& counts) {
  const Eigen::Index n = x.rows(), d = x.cols();
  sums.setZero();
  counts.setZero();
  for (Eigen::Index i = 0; i < n;) {
    const int label = labels[static_cast<std::size_t>(i)];
    Eigen::Index end = i + 1;
    while (end < n && labels[static_cast<std::size_t>(end)] == label) ++end;
    switch (d) {
      case 1: add_run<1>(x, i, end, label, sums); break;
      case 2: add_run<2>(x, i, end, label, sums); break;
      case 3: add_run<3>(x, i, end, label, sums); break;
      default:
        for (Eigen::Index j = 0; j < d; ++j) {
          double running = sums(j, label);
          for (Eigen::Index s = i; s < end; ++s) running += x(s, j);
          sums(j, label) = running;
        }
    }
    counts[label] += static_cast<double>(end - i);  // exact: whole numbers below 2^53
    i = end;
  }
}

/// Lloyd iterations from `centres` until no label changes, the centres move less than
/// `shift_tol` (sum of squared centre shifts), or `max_iter` updates. An empty cluster's centre
/// moves to the sample farthest from its own centre.
Clustering lloyd(const Samples& x, Eigen::MatrixXd centres, int max_iter, double shift_tol) {
  const Eigen::Index n = x.rows(), d = x.cols(), k = centres.cols();
  Clustering out;
  out.labels.assign(static_cast<std::size_t>(n), -1);
  Eigen::ArrayXd distance(n);
  assign(x, centres, out.labels, distance);
  Eigen::MatrixXd sums(d, k);
  Eigen::VectorXd counts(k);
  for (int it = 0; it < max_iter; ++it) {
    const Eigen::MatrixXd previous = centres;
    cluster_sums(x, out.labels, sums, counts);
    bool relocated = false;
    for (Eigen::Index c = 0; c < k; ++c) {
      if (counts[c] > 0.0) {
        centres.col(c) = sums.col(c) / counts[c];
      } else {
        Eigen::Index far = 0;
        distance.maxCoeff(&far);
        centres.col(c) = x.row(far).transpose();
        distance[far] = 0.0;
        relocated = true;
      }
    }
    const Eigen::Index changed = assign(x, centres, out.labels, distance);
    if (!relocated && (changed == 0 || (centres - previous).squaredNorm() <= shift_tol)) break;
  }
  out.centres = std::move(centres);
  out.sse = distance.sum();
  return out;
}

/// Best (lowest SSE) of `restarts` seeded k-means runs. Lloyd stops as scikit-learn's KMeans does:
/// when the squared centre shifts sum to at most 1e-4 x the mean per-coordinate data variance.
Clustering kmeans(const Samples& x, int k, Seeding seeding, int restarts, int max_iter, Rng& rng) {
  const double variance =
      (x.rowwise() - x.colwise().mean()).colwise().squaredNorm().sum() / static_cast<double>(x.rows() * x.cols());
  Clustering best;
  for (int r = 0; r < restarts; ++r) {
    Eigen::MatrixXd centres =
        seeding == Seeding::kKMeansPlusPlus ? seed_kmeans_plus_plus(x, k, rng) : seed_random(x, k, rng);
    Clustering run = lloyd(x, std::move(centres), max_iter, 1e-4 * variance);
    if (r == 0 || run.sse < best.sse) best = std::move(run);
  }
  return best;
}

/// The Gaussians of a hard partition: weight = share of samples, mean and covariance (+ reg_covar I)
/// of each cluster. An empty cluster gets weight 0 (EM re-seeds it).
std::vector<Gaussian> gaussians_from_labels(const Samples& x, const Clustering& c, double reg_covar) {
  const Eigen::Index n = x.rows(), d = x.cols(), k = c.centres.cols();
  std::vector<Gaussian> out(static_cast<std::size_t>(k));
  Eigen::VectorXd counts(k);
  Eigen::MatrixXd sums(d, k);
  cluster_sums(x, c.labels, sums, counts);
  for (Eigen::Index j = 0; j < k; ++j) {
    Gaussian& g = out[static_cast<std::size_t>(j)];
    g.weight = counts[j] / static_cast<double>(n);
    g.mean = counts[j] > 0.0 ? Eigen::VectorXd(sums.col(j) / counts[j]) : Eigen::VectorXd(c.centres.col(j));
    g.cov = Eigen::MatrixXd::Zero(d, d);
  }
  Eigen::VectorXd diff(d);
  for (Eigen::Index i = 0; i < n; ++i) {
    Gaussian& g = out[static_cast<std::size_t>(c.labels[static_cast<std::size_t>(i)])];
    diff.noalias() = x.row(i).transpose() - g.mean;
    g.cov.selfadjointView<Eigen::Lower>().rankUpdate(diff);
  }
  for (Eigen::Index j = 0; j < k; ++j) {
    Gaussian& g = out[static_cast<std::size_t>(j)];
    const Eigen::MatrixXd scatter = g.cov.selfadjointView<Eigen::Lower>();
    g.cov = scatter;
    if (counts[j] > 0.0) g.cov /= counts[j];
    g.cov.diagonal().array() += reg_covar;
  }
  return out;
}

}  // namespace
}  // namespace inklearn::gmm_plugin
