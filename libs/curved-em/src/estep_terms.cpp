// The vectorised passes of the engine (detail.hpp): the E-step's over the samples, component by
// component (estep_terms, estep_exponentials), and the arc lengths of a batch of projections.
#include <algorithm>

#include "detail.hpp"
#include "inklearn/simd/clones.hpp"
#include "inklearn/simd/exp.hpp"
#include "inklearn/simd/log.hpp"

namespace inklearn::curved::detail {

INKLEARN_SIMD_CLONES
void estep_terms(const double* x0, const double* x1, Eigen::Index N, const Work& k, double log_roots,
                 double* __restrict term, double* __restrict y1, double* __restrict y2) {
  const double t0 = k.T[0], t1 = k.T[1], log_norm = k.log_norm;
  if (k.type == AxisType::kLinear) {
    const double p00 = k.p00, p01 = k.p01, p11 = k.p11;
    for (Eigen::Index n = 0; n < N; ++n) {
      const double d0 = x0[n] - t0, d1 = x1[n] - t1;
      const double maha = p00 * d0 * d0 + 2.0 * p01 * d0 * d1 + p11 * d1 * d1;
      term[n] = log_norm + std::max(-0.5 * maha, kLogFloor);
    }
    return;
  }
  // The bound of curved_bound (estep.hpp): every root has |l1| >= |z| and l2^2 = (y1 - z)^2 +
  // (y2 - b - c z^2)^2, so the exponent is at least max(y1^2 / (S1 + S2), min_{u >= 0} u / S1 +
  // (e0 - c u)^2 / S2) with e0 = y2 - b.
  const double q00 = k.Q(0, 0), q01 = k.Q(0, 1), q10 = k.Q(1, 0), q11 = k.Q(1, 1);
  const double c = k.c, b = k.b, bound_s = k.bound_s, shift = k.bound_shift, inv_s1 = k.inv_s1, inv_s2 = k.inv_s2;
  const double top = log_norm + log_roots;
  for (Eigen::Index n = 0; n < N; ++n) {
    const double d0 = x0[n] - t0, d1 = x1[n] - t1;
    const double u1 = q00 * d0 + q01 * d1, u2 = q10 * d0 + q11 * d1;
    y1[n] = u1;
    y2[n] = u2;
    const double a = u1 * u1 / bound_s;
    const double e0 = u2 - b;
    double h = e0 * e0 * inv_s2;
    if (c != 0.0) {
      const double u = (e0 - shift) / c;
      const double r = e0 - c * u;
      const double hu = u * inv_s1 + r * r * inv_s2;
      h = u > 0.0 ? hu : h;
    }
    term[n] = top - 0.5 * std::max(a, h);
  }
}

INKLEARN_SIMD_CLONES
void estep_exponentials(const double* lw, int K, Eigen::Index N, const double* best, double prune, double* __restrict e,
                        double* __restrict sum, double* __restrict log_sum) {
  for (int i = 0; i < K; ++i) {
    const double* __restrict l = lw + static_cast<std::ptrdiff_t>(i) * N;
    double* __restrict ei = e + static_cast<std::ptrdiff_t>(i) * N;
    for (Eigen::Index n = 0; n < N; ++n) {
      const double v = simd::exp_nonpositive(l[n] - best[n]);
      ei[n] = l[n] < best[n] - prune ? 0.0 : v;
    }
    if (i == 0)
      for (Eigen::Index n = 0; n < N; ++n) sum[n] = ei[n];
    else
      for (Eigen::Index n = 0; n < N; ++n) sum[n] += ei[n];
  }
  for (Eigen::Index n = 0; n < N; ++n) log_sum[n] = simd::log_positive(sum[n]);
}

INKLEARN_SIMD_CLONES
void arc_lengths(double c, const double* z, std::size_t n, double* __restrict l1) {
  for (std::size_t j = 0; j < n; ++j) l1[j] = arc_length_kernel(c, z[j]);
}

}  // namespace inklearn::curved::detail
