/// \file kernels.cpp
/// The EM pass's and k-means' per-block kernels (kernels.hpp): plain loops over the block's
/// samples that GCC vectorises, compiled twice (x86-64-v3 and generic x86-64) and dispatched when
/// the plugin is loaded. Both clones do the same IEEE operations in the same order (no FMA
/// contraction: -ffp-contract=off; sums in a fixed number of lanes), so a fit does not depend on
/// the CPU. tests/kernels_tests.cpp checks them against direct computations.
#include "kernels.hpp"

#include <cmath>

#include "inklearn/simd/clones.hpp"
#include "inklearn/simd/exp.hpp"

namespace inklearn::gmm_plugin {
namespace {

/// SIMD lanes of the sums over samples: eight running sums, lane l taking samples b = l mod 8,
/// combined pairwise. A fixed number of lanes (not the vector width) keeps the rounding, hence
/// the fit, the same in both clones: two 4-wide AVX2 vectors or four SSE2 ones (independent
/// chains of additions either way).
constexpr std::ptrdiff_t kLanes = 8;

/// Sum of f(b) over b in [0, len), in kLanes lanes.
template <class F>
[[gnu::always_inline]] inline double lane_reduce(std::ptrdiff_t len, F f) {
  double lane[kLanes] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  std::ptrdiff_t b = 0;
  for (; b + kLanes <= len; b += kLanes)
    for (std::ptrdiff_t l = 0; l < kLanes; ++l) lane[l] += f(b + l);
  for (std::ptrdiff_t l = 0; b < len; ++b, ++l) lane[l] += f(b);
  return ((lane[0] + lane[4]) + (lane[2] + lane[6])) + ((lane[1] + lane[5]) + (lane[3] + lane[7]));
}

/// Sum of a[0..len).
[[gnu::always_inline]] inline double lane_sum(const double* __restrict a, std::ptrdiff_t len) {
  return lane_reduce(len, [a](std::ptrdiff_t b) { return a[b]; });
}

/// Sum of a[b] c[b] over [0, len).
[[gnu::always_inline]] inline double lane_dot(const double* __restrict a, const double* __restrict c,
                                              std::ptrdiff_t len) {
  return lane_reduce(len, [a, c](std::ptrdiff_t b) { return a[b] * c[b]; });
}

/// Samples per product of per-sample sums in the log-likelihood: each sum lies in [1, K], so a
/// product of 16 stays finite for any K below 1e19 (1e48 at the parameter's bound K = 1000).
constexpr std::ptrdiff_t kProductGroup = 16;

}  // namespace

/// The whitening of estep_block for D known at compile time: the same operations per sample in
/// the same order (y_j = (x_j - mu_j) / L_jj, minus sub_ji y_i for i < j in order; |y|^2 summed
/// from j = 0), in one pass over the block that keeps y and |y|^2 in registers.
template <int D>
[[gnu::always_inline]] inline void whiten_fixed(const Block& block, int k) {
  const ComponentFactor& f = block.factors[k];
  double* __restrict lp = block.lp + k * kBlock;
  double* __restrict y[D];
  const double* __restrict x[D];
  double mean[D], inv[D], sub[D][D];
  for (int j = 0; j < D; ++j) {
    y[j] = block.y + (k * D + j) * kBlock;
    x[j] = block.x + j * block.stride;
    mean[j] = f.mean[j];
    inv[j] = f.inv_diag[j];
    for (int i = 0; i < j; ++i) sub[j][i] = f.sub[j + i * D];
  }
  const double log_norm = f.log_norm;
  for (std::ptrdiff_t b = 0; b < block.len; ++b) {
    double v[D];
    double norm2 = 0.0;
    for (int j = 0; j < D; ++j) {
      v[j] = (x[j][b] - mean[j]) * inv[j];
      for (int i = 0; i < j; ++i) v[j] -= sub[j][i] * v[i];
      y[j][b] = v[j];
      norm2 = j == 0 ? v[j] * v[j] : norm2 + v[j] * v[j];
    }
    lp[b] = log_norm - 0.5 * norm2;
  }
}

INKLEARN_SIMD_CLONES
double estep_block(const Block& block, double* per_sample) {
  const std::ptrdiff_t len = block.len, d = block.d;
  // lp = log w_k - |y|^2 / 2 with y = L^-1 (x - mu), by forward substitution, coordinate by
  // coordinate over the whole block (in one pass per component for D = 2 and 3).
  for (int k = 0; k < block.k; ++k) {
    if (d == 2) {
      whiten_fixed<2>(block, k);
      continue;
    }
    if (d == 3) {
      whiten_fixed<3>(block, k);
      continue;
    }
    const ComponentFactor& f = block.factors[k];
    double* __restrict norm2 = block.lp + k * kBlock;
    for (std::ptrdiff_t j = 0; j < d; ++j) {
      double* __restrict yj = block.y + (k * d + j) * kBlock;
      const double* __restrict xj = block.x + j * block.stride;
      const double mean = f.mean[j], inv = f.inv_diag[j];
      for (std::ptrdiff_t b = 0; b < len; ++b) yj[b] = (xj[b] - mean) * inv;
      for (std::ptrdiff_t i = 0; i < j; ++i) {
        const double s = f.sub[j + i * d];
        const double* __restrict yi = block.y + (k * d + i) * kBlock;
        for (std::ptrdiff_t b = 0; b < len; ++b) yj[b] -= s * yi[b];
      }
      if (j == 0)
        for (std::ptrdiff_t b = 0; b < len; ++b) norm2[b] = yj[b] * yj[b];
      else
        for (std::ptrdiff_t b = 0; b < len; ++b) norm2[b] += yj[b] * yj[b];
    }
    const double log_norm = f.log_norm;
    for (std::ptrdiff_t b = 0; b < len; ++b) norm2[b] = log_norm - 0.5 * norm2[b];
  }
  // Log-sum-exp per sample: top = max_k lp, sum = sum_k e^(lp - top) in [1, K].
  double* __restrict top = block.top;
  double* __restrict sum = block.sum;
  for (std::ptrdiff_t b = 0; b < len; ++b) top[b] = block.lp[b];
  for (int k = 1; k < block.k; ++k) {
    const double* __restrict lp = block.lp + k * kBlock;
    for (std::ptrdiff_t b = 0; b < len; ++b) top[b] = lp[b] > top[b] ? lp[b] : top[b];
  }
  for (int k = 0; k < block.k; ++k) {
    double* __restrict r = block.lp + k * kBlock;
    for (std::ptrdiff_t b = 0; b < len; ++b) r[b] = simd::exp_nonpositive(r[b] - top[b]);
    if (k == 0)
      for (std::ptrdiff_t b = 0; b < len; ++b) sum[b] = r[b];
    else
      for (std::ptrdiff_t b = 0; b < len; ++b) sum[b] += r[b];
  }
  // sum_b log p(x_b) = sum_b top_b + sum_b log sum_b: the logarithms taken of products of
  // kProductGroup sums (one log per group instead of one per sample), or per sample when asked.
  double total = lane_sum(top, len);
  if (per_sample != nullptr) {
    for (std::ptrdiff_t b = 0; b < len; ++b) {
      per_sample[b] = top[b] + std::log(sum[b]);
      total += std::log(sum[b]);
    }
  } else {
    for (std::ptrdiff_t g = 0; g < len; g += kProductGroup) {
      const std::ptrdiff_t end = g + kProductGroup < len ? g + kProductGroup : len;
      double product = 1.0;
      for (std::ptrdiff_t b = g; b < end; ++b) product *= sum[b];
      total += std::log(product);
    }
  }
  for (std::ptrdiff_t b = 0; b < len; ++b) sum[b] = 1.0 / sum[b];
  for (int k = 0; k < block.k; ++k) {
    double* __restrict r = block.lp + k * kBlock;
    for (std::ptrdiff_t b = 0; b < len; ++b) r[b] *= sum[b];
  }
  return total;
}

INKLEARN_SIMD_CLONES
void accumulate_block(const Block& block, double* count, double* first, double* second) {
  const std::ptrdiff_t len = block.len, d = block.d;
  double* __restrict weighted = block.sum;  // free after estep_block
  for (int k = 0; k < block.k; ++k) {
    const double* __restrict r = block.lp + k * kBlock;
    double* s2 = second + k * d * d;
    count[k] += lane_sum(r, len);
    for (std::ptrdiff_t i = 0; i < d; ++i) {
      const double* __restrict yi = block.y + (k * d + i) * kBlock;
      for (std::ptrdiff_t b = 0; b < len; ++b) weighted[b] = r[b] * yi[b];
      first[i + k * d] += lane_sum(weighted, len);
      for (std::ptrdiff_t j = i; j < d; ++j) s2[i + j * d] += lane_dot(weighted, block.y + (k * d + j) * kBlock, len);
    }
  }
}

namespace {

/// out[b] = sum_j (x_j[b] - centre_j)^2, j = 0, 1, .. in order.
[[gnu::always_inline]] inline void distances_to(const double* x, std::ptrdiff_t stride, std::ptrdiff_t len, int d,
                                                const double* centre, double* __restrict out) {
  const double* __restrict x0 = x;
  const double c0 = centre[0];
  for (std::ptrdiff_t b = 0; b < len; ++b) out[b] = (x0[b] - c0) * (x0[b] - c0);
  for (std::ptrdiff_t j = 1; j < d; ++j) {
    const double* __restrict xj = x + j * stride;
    const double cj = centre[j];
    for (std::ptrdiff_t b = 0; b < len; ++b) out[b] += (xj[b] - cj) * (xj[b] - cj);
  }
}

}  // namespace

INKLEARN_SIMD_CLONES
void squared_distances(const double* x, std::ptrdiff_t stride, std::ptrdiff_t len, int d, const double* centre,
                       double* out) {
  distances_to(x, stride, len, d, centre, out);
}

INKLEARN_SIMD_CLONES
void nearest_centres(const double* x, std::ptrdiff_t stride, std::ptrdiff_t len, int d, const double* centres, int k,
                     double* dist, double* nearest, double* which) {
  double* __restrict current = dist;
  double* __restrict best = nearest;
  double* __restrict index = which;
  distances_to(x, stride, len, d, centres, best);
  for (std::ptrdiff_t b = 0; b < len; ++b) index[b] = 0.0;
  for (int c = 1; c < k; ++c) {
    distances_to(x, stride, len, d, centres + static_cast<std::ptrdiff_t>(c) * d, current);
    // Running minimum and its index, branch-free (index += closer (label - index) is exact:
    // small integers times 0 or 1).
    const auto label = static_cast<double>(c);
    for (std::ptrdiff_t b = 0; b < len; ++b) {
      const double value = current[b], old = best[b];
      const auto closer = static_cast<double>(value < old);
      best[b] = value < old ? value : old;
      index[b] += closer * (label - index[b]);
    }
  }
}

}  // namespace inklearn::gmm_plugin
