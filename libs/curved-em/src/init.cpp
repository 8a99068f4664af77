// Initial partitions of the curved-axis EM engine (method.md §2.2): k-means++ seeds with Lloyd's
// k-means (Hamerly's bounds), equal chunks along the principal axis, or fuzzy C-means.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "detail.hpp"
#include "inklearn/simd/clones.hpp"

namespace inklearn::curved::detail {
namespace {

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

// Adds the block's u^2 x, u^2 y and u^2 of G components (from i0) to their sums: 3 G running
// sums in registers, each over the samples in order (independent chains of additions).
template <int G>
[[gnu::always_inline]] inline void add_fcm_sums(const double* __restrict u, const double* __restrict a,
                                                const double* __restrict b, Eigen::Index len, int i0,
                                                double* __restrict sx, double* __restrict sy, double* __restrict mass) {
  double ax[G], ay[G], am[G];
  for (int j = 0; j < G; ++j) ax[j] = sx[i0 + j], ay[j] = sy[i0 + j], am[j] = mass[i0 + j];
  for (Eigen::Index n = 0; n < len; ++n)
    for (int j = 0; j < G; ++j) {
      const double v = u[(i0 + j) * kFcmBlock + n];
      const double u2 = v * v;
      ax[j] += u2 * a[n];
      ay[j] += u2 * b[n];
      am[j] += u2;
    }
  for (int j = 0; j < G; ++j) sx[i0 + j] = ax[j], sy[i0 + j] = ay[j], mass[i0 + j] = am[j];
}

}  // namespace

INKLEARN_SIMD_CLONES
void fcm_pass(const double* x0, const double* x1, Eigen::Index N, int K, const double* cx, const double* cy, double* w,
              double* sx, double* sy, double* mass, double* scratch) {
  double sum[kFcmBlock];
  for (Eigen::Index start = 0; start < N; start += kFcmBlock) {
    const Eigen::Index len = std::min(kFcmBlock, N - start);
    const double* __restrict a = x0 + start;
    const double* __restrict b = x1 + start;
    // Across the block's samples: 1 / max(d^2, 1e-12) per component, their sum in component order,
    // the memberships.
    for (int i = 0; i < K; ++i) {
      double* __restrict u = scratch + i * kFcmBlock;
      const double ci = cx[i], di = cy[i];
      for (Eigen::Index n = 0; n < len; ++n) {
        const double dx = a[n] - ci, dy = b[n] - di;
        u[n] = 1.0 / std::max(dx * dx + dy * dy, 1e-12);
      }
    }
    for (Eigen::Index n = 0; n < len; ++n) sum[n] = scratch[n];
    for (int i = 1; i < K; ++i) {
      const double* __restrict u = scratch + i * kFcmBlock;
      for (Eigen::Index n = 0; n < len; ++n) sum[n] += u[n];
    }
    for (int i = 0; i < K; ++i) {
      double* __restrict u = scratch + i * kFcmBlock;
      for (Eigen::Index n = 0; n < len; ++n) u[n] /= sum[n];
      if (w != nullptr)
        for (Eigen::Index n = 0; n < len; ++n) w[i + (start + n) * K] = u[n];
    }
    if (sx == nullptr) continue;
    int i0 = 0;
    for (; i0 + 4 <= K; i0 += 4) add_fcm_sums<4>(scratch, a, b, len, i0, sx, sy, mass);
    switch (K - i0) {
      case 3:
        add_fcm_sums<3>(scratch, a, b, len, i0, sx, sy, mass);
        break;
      case 2:
        add_fcm_sums<2>(scratch, a, b, len, i0, sx, sy, mass);
        break;
      case 1:
        add_fcm_sums<1>(scratch, a, b, len, i0, sx, sy, mass);
        break;
      default:
        break;
    }
  }
}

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
    const std::vector<Eigen::Vector2d> seeds = kmeanspp_seeds(X, K, rng, d2);
    const auto k = static_cast<std::size_t>(K);
    std::vector<double> cx(k), cy(k), sx(k), sy(k), mass(k), scratch(k * kFcmBlock);
    for (std::size_t i = 0; i < k; ++i) cx[i] = seeds[i][0], cy[i] = seeds[i][1];
    const double *x0 = X.col(0).data(), *x1 = X.col(1).data();  // contiguous columns (inner stride 1)
    std::vector<double> last_cx, last_cy;  // the centres of the last pass, whose memberships are kept
    for (int iter = 0; iter < 100; ++iter) {
      std::fill(sx.begin(), sx.end(), 0.0);
      std::fill(sy.begin(), sy.end(), 0.0);
      std::fill(mass.begin(), mass.end(), 0.0);
      fcm_pass(x0, x1, N, K, cx.data(), cy.data(), nullptr, sx.data(), sy.data(), mass.data(), scratch.data());
      last_cx = cx;
      last_cy = cy;
      double moved = 0.0;
      for (std::size_t i = 0; i < k; ++i) {
        const Eigen::Vector2d c(sx[i] / mass[i], sy[i] / mass[i]);
        moved = std::max(moved, (c - Eigen::Vector2d(cx[i], cy[i])).norm());
        cx[i] = c[0], cy[i] = c[1];
      }
      if (moved < 1e-6) break;
    }
    fcm_pass(x0, x1, N, K, last_cx.data(), last_cy.data(), w.data(), nullptr, nullptr, nullptr, scratch.data());
    return w.array().square().matrix();
  }
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXi labels, best_labels;
  Eigen::VectorXd d2;
  Lloyd lloyd;
  for (int r = 0; r < o.kmeans_restarts; ++r) {
    std::vector<Eigen::Vector2d> centres = kmeanspp_seeds(X, K, rng, d2);
    const double sse = lloyd.run(X, centres, labels);
    if (r == 0 || sse < best) {  // the first restart's labels even when no SSE is finite
      best = sse;
      best_labels.swap(labels);
    }
  }
  for (Eigen::Index n = 0; n < N; ++n) w(best_labels[n], n) = 1.0;
  return w;
}

}  // namespace inklearn::curved::detail
