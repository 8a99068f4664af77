// The vectorised passes of the engine (detail.hpp): the E-step's over the samples, component by
// component (estep_terms, estep_exponentials), and the roots and arc lengths of a batch of
// projections.
#include <algorithm>
#include <limits>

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
void estep_order(const double* __restrict term, int i, bool curved, Eigen::Index N, double* __restrict lw,
                 double* __restrict best, double* __restrict first, double* __restrict first_term) {
  if (i == 0)
    for (Eigen::Index n = 0; n < N; ++n) best[n] = kNegInf, first[n] = -1.0, first_term[n] = kNegInf;
  const auto index = static_cast<double>(i);
  if (!curved) {
    for (Eigen::Index n = 0; n < N; ++n) {
      lw[n] = term[n];
      best[n] = best[n] < term[n] ? term[n] : best[n];  // std::max(best, term)
    }
    return;
  }
  for (Eigen::Index n = 0; n < N; ++n) {
    const bool take = first[n] < 0.0 ? true : term[n] > first_term[n];
    first[n] = take ? index : first[n];
    first_term[n] = take ? term[n] : first_term[n];
  }
}

INKLEARN_SIMD_CLONES
void estep_outputs(const double* __restrict l, const double* __restrict e, const double* __restrict inv_sum, int K,
                   Eigen::Index N, double* __restrict lw, double* __restrict post) {
  for (Eigen::Index n = 0; n < N; ++n)
    post[n * K] = e[n] * inv_sum[n];  // a sum of 1 (the best term alone): a product that changes nothing
  if (lw != nullptr)
    for (Eigen::Index n = 0; n < N; ++n) lw[n * K] = l[n];
}

INKLEARN_SIMD_CLONES
void cached_log_terms(const RootSet* roots, const std::uint32_t* stamps, Eigen::Index N, const Work& k,
                      double* __restrict out) {
  const std::uint32_t version = k.version;
  const double log_norm = k.log_norm, inv_s1 = k.inv_s1, inv_s2 = k.inv_s2;
  for (Eigen::Index n = 0; n < N; ++n) {
    const RootSet& g = roots[n];
    const double t = -0.5 * (g.l1[0] * g.l1[0] * inv_s1 + g.l2[0] * g.l2[0] * inv_s2);
    const double v = log_norm + (t < kLogFloor ? kLogFloor : t);  // log_norm + log_kernel(g, ...)
    out[n] = (stamps[n] == version) & (g.count == 1) ? v : std::numeric_limits<double>::quiet_NaN();
  }
}

namespace {

/// Newton's start of monotone_root (geometry.cpp) for n cubics: the bracket [lo, hi] =
/// [min(0, e), max(0, e)] with e = y1 / k, and z = start if it lies strictly inside, else e.
INKLEARN_SIMD_CLONES
void newton_start(const double* __restrict k, const double* __restrict y1, const double* __restrict start,
                  std::size_t n, double* __restrict z, double* __restrict lo, double* __restrict hi) {
  for (std::size_t j = 0; j < n; ++j) {
    const double e = y1[j] / k[j];
    const double l = e < 0.0 ? e : 0.0, h = 0.0 < e ? e : 0.0;  // std::min(0.0, e), std::max(0.0, e)
    lo[j] = l;
    hi[j] = h;
    z[j] = (start[j] > l) & (start[j] < h) ? start[j] : e;
  }
}

/// One step of monotone_root's loop for n cubics at once, branch-free: the bracket narrowed by the
/// sign of f(z), the Newton step or the bracket's midpoint, into (z, lo, hi); done[j] = 1 where
/// monotone_root returns (f(z) = 0: z; a small step inside the bracket: the step's end).
INKLEARN_SIMD_CLONES
void newton_step(double c2x2, std::size_t n, const double* __restrict k, const double* __restrict y1,
                 double* __restrict z, double* __restrict lo, double* __restrict hi, double* __restrict done) {
  // Selects only (nested where `&&` would be), so that the loop vectorises.
  for (std::size_t j = 0; j < n; ++j) {
    const double x = z[j];
    const double f = (c2x2 * x * x + k[j]) * x - y1[j];
    const double h = f > 0.0 ? x : hi[j];
    const double l = f > 0.0 ? lo[j] : x;
    const double step = f / (3.0 * c2x2 * x * x + k[j]);
    const double next = x - step;
    const double mid = 0.5 * (l + h);
    const double moved = next >= l ? (next <= h ? next : mid) : mid;  // the step, or bisection outside [l, h]
    const double small = std::abs(step) <= 1e-8 * (1.0 + std::abs(x)) ? 1.0 : 0.0;
    const double converged = next >= l ? (next <= h ? small : 0.0) : 0.0;
    z[j] = f == 0.0 ? x : moved;
    lo[j] = l;
    hi[j] = h;
    done[j] = f == 0.0 ? 1.0 : converged;
  }
}

}  // namespace

void monotone_roots(double c2x2, NewtonScratch& s, double* root) {
  const std::size_t n = s.k.size();
  for (auto* v : {&s.z, &s.lo, &s.hi, &s.done}) v->resize(n);
  s.lane.resize(n);
  newton_start(s.k.data(), s.y1.data(), s.start.data(), n, s.z.data(), s.lo.data(), s.hi.data());
  for (std::size_t j = 0; j < n; ++j) s.lane[j] = j;
  // The cubics still iterating are kept at the front (in their order) after every step.
  std::size_t m = n;
  for (int it = 0; it < kNewtonSteps && m > 0; ++it) {
    newton_step(c2x2, m, s.k.data(), s.y1.data(), s.z.data(), s.lo.data(), s.hi.data(), s.done.data());
    std::size_t kept = 0;
    for (std::size_t j = 0; j < m; ++j) {
      if (s.done[j] != 0.0) {
        root[s.lane[j]] = s.z[j];
        continue;
      }
      s.z[kept] = s.z[j], s.lo[kept] = s.lo[j], s.hi[kept] = s.hi[j];
      s.k[kept] = s.k[j], s.y1[kept] = s.y1[j], s.lane[kept] = s.lane[j];
      ++kept;
    }
    m = kept;
  }
  for (std::size_t j = 0; j < m; ++j) root[s.lane[j]] = s.z[j];
}

INKLEARN_SIMD_CLONES
void arc_lengths(double c, const double* z, std::size_t n, double* __restrict l1) {
  for (std::size_t j = 0; j < n; ++j) l1[j] = arc_length_kernel(c, z[j]);
}

}  // namespace inklearn::curved::detail
