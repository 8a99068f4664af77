#pragma once
// Internals of the curved-axis EM engine (method.md §2), split along the sections of the algorithm:
//   geometry.cpp   projections onto a parabola, parabola least squares, second moments
//   state.cpp      the working component state (Work) and its conversion to and from Component
//   estep.hpp      the pruned E-step (its per-component pass over the samples: estep_terms.cpp)
//   mstep.hpp      the M-step (frame, parabola, degenerate rule, variances, m_step_guard)
//   init.cpp       initial partitions (k-means++ with Lloyd/Hamerly, chunks, fuzzy C-means)
//   fuzzy.cpp      the fuzzy C-means phase of FGMM (§2.6)
//   em.cpp         the EM loop, empty components, BIC selection, evaluation of a given mixture
//   params.cpp     the plugin parameter tables and their translation to Options
// The E- and M-steps are headers included by em.cpp alone, so the EM loop inlines them as before
// the split. Hot loops are allocation-free and single-threaded.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/QR>

#include "inklearn/core/rng.hpp"
#include "inklearn/curved_em/curved_em.hpp"
#include "inklearn/simd/log.hpp"

namespace inklearn::curved::detail {

constexpr double kLog2Pi = 1.8378770664093454836;
constexpr double kLogFloor = -700.0;  // method.md §2.3.6, as in Mixture
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

inline int max_roots(curve::ProjectionRule rule) {
  switch (rule) {
    case curve::ProjectionRule::kNearest:
      return 1;
    case curve::ProjectionRule::kMinima:
      return 2;
    case curve::ProjectionRule::kAllRoots:
      return 3;
  }
  return 3;
}

// log(sum_j exp(a_j)) of up to three values.
inline double log_sum_exp(const double* a, int n) {
  double top = a[0];
  for (int j = 1; j < n; ++j) top = std::max(top, a[j]);
  double s = 0.0;
  for (int j = 0; j < n; ++j) s += std::exp(a[j] - top);
  return top + std::log(s);
}

// Sums of the weighted normal equations of y2 = c y1^2 + b (method.md §2.4.4).
struct ParabolaSums {
  double s40 = 0, s20 = 0, s00 = 0, s21 = 0, s01 = 0;
  void add(double y1, double y2, double w) {
    const double q = y1 * y1;
    s40 += w * q * q;
    s20 += w * q;
    s00 += w;
    s21 += w * q * y2;
    s01 += w * y2;
  }
  Parabola solve() const {  // pseudo-inverse: all y1 = 0 gives c = 0
    Eigen::Matrix2d A;
    A << s40, s20, s20, s00;
    const Eigen::Vector2d cb = A.completeOrthogonalDecomposition().solve(Eigen::Vector2d(s21, s01));
    return {cb[0], cb[1]};
  }
};

/// Signed arc length from the vertex of y2 = c y1^2 + b (c != 0) to abscissa z, as
/// curve::arc_length (relative difference below 1e-12): z + (2/3) c^2 z^3 for |2 c z| < 2e-4, else
/// (z r + asinh(a) / (2 |c|)) / 2 with a = 2 |c| z, r = sqrt(1 + a^2), asinh(|a|) = log(|a| + r) by
/// simd::log_positive, so that it vectorises in arc_lengths.
[[gnu::always_inline]] inline double arc_length_kernel(double c, double z) {
  const double a = 2.0 * std::abs(c) * z;
  const double series = z + (2.0 / 3.0) * c * c * z * z * z;
  const double r = std::sqrt(1.0 + a * a);
  const double closed = 0.5 * z * r + std::copysign(simd::log_positive(std::abs(a) + r), a) / (4.0 * std::abs(c));
  return std::abs(a) < 2e-4 ? series : closed;
}

/// arc_length_kernel(c, z[j]) into l1[j] for j < n, c != 0. Cloned by CPU with the same bits on
/// every CPU (-ffp-contract=off) and as the kernel called on one value (project_roots_from).
void arc_lengths(double c, const double* z, std::size_t n, double* l1);

/// project_roots with a warm start: when the cubic is monotone (one root, whatever the rule) the
/// root is found by Newton from `hint` (the foot on the previous curve), else curve::project.
RootSet project_roots_from(double c, double b, double y1, double y2, curve::ProjectionRule rule, double hint);

/// Iteration cap of monotone_root and monotone_roots.
constexpr int kNewtonSteps = 60;

/// Work buffers of monotone_roots, reused across calls: the caller sets k, y1 and start (n
/// cubics each); the others are its own.
struct NewtonScratch {
  std::vector<double> k, y1, start, z, lo, hi, done;
  std::vector<std::size_t> lane;
};

/// monotone_root (geometry.cpp) of the n = s.k.size() increasing cubics 2c^2 z^3 + k[j] z - y1[j]
/// (c2x2 = 2c^2, k[j] > 0) from s.start[j] into root[j]: the same steps and bits as one cubic at a
/// time, each step taken for all the cubics still iterating in one vectorised pass. Reorders s.k
/// and s.y1.
void monotone_roots(double c2x2, NewtonScratch& s, double* root);

/// Work buffers of project_batch, reused across calls.
struct BatchScratch {
  std::vector<double> z, l1;
  std::vector<std::size_t> at;
  NewtonScratch newton;
};

/// project_roots_from of `count` points (y1[j], y2[j]) with warm starts hint[j] into out[j], the
/// same values, with the arc lengths of the single roots taken in one pass (arc_lengths).
void project_batch(double c, double b, const double* y1, const double* y2, const double* hint, std::size_t count,
                   curve::ProjectionRule rule, RootSet* out, BatchScratch& scratch);

/// Accumulates one sample's contribution to the second moments (method.md §2.4.6).
void add_second_moments(const RootSet& g, double w, double prev_s1, double prev_s2, RootWeights rw, double& a1,
                        double& a2);

/// log of Eq. 11's sum over the roots without the normaliser, clamped at kLogFloor (the E-step's
/// value of log p minus log alpha and the normaliser).
double log_kernel(const RootSet& g, double inv_s1, double inv_s2);

/// One component as the engine iterates it.
struct Work {
  AxisType type = AxisType::kLinear;
  double alpha = 0.0;
  Eigen::Vector2d T = Eigen::Vector2d::Zero();
  Eigen::Matrix2d Q = Eigen::Matrix2d::Identity();
  double c = 0.0, b = 0.0, s1 = 1.0, s2 = 1.0;
  Eigen::Matrix2d S = Eigen::Matrix2d::Identity();  // LINEAR covariance
  double lambda_major = 1.0;
  int disagree = 0;           // hysteresis counter of the degenerate rule
  std::uint32_t version = 0;  // curve version: keys the projection cache
  // Derived by prepare():
  double log_norm = 0.0;  // log alpha + log of the density's normaliser
  double inv_s1 = 1.0, inv_s2 = 1.0;
  double bound_s = 2.0, bound_shift = 0.0;  // CURVED: s1 + s2 and s2 / (2 s1 c) (the E-step's bound)
  double p00 = 1.0, p01 = 0.0, p11 = 1.0;   // LINEAR precision
};

/// Derives log_norm, the inverse variances and the LINEAR precision from the parameters.
void prepare(Work& k);
Component to_component(const Work& k);
Work from_component(const Component& c);

// Projection results of (component, sample) pairs for the current curve version of each component:
// computed once per curve, used by the variance pass of the M-step and by the next E-step.
class ProjectionCache {
 public:
  void reset(int k, Eigen::Index n) {
    n_ = n;
    roots_.assign(static_cast<std::size_t>(k) * static_cast<std::size_t>(n), RootSet{});
    stamp_.assign(roots_.size(), 0u);
  }
  const RootSet& get(int i, Eigen::Index n, const Work& k, double y1, double y2, curve::ProjectionRule rule) {
    const std::size_t at = index(i, n);
    if (stamp_[at] != k.version) {
      roots_[at] = project_roots_from(k.c, k.b, y1, y2, rule, hint(i, n));
      stamp_[at] = k.version;
    }
    return roots_[at];
  }
  /// The foot abscissa of the entry's curve, the warm start of the next projection (NaN: none).
  double hint(int i, Eigen::Index n) const {
    const std::size_t at = index(i, n);
    return stamp_[at] != 0 ? roots_[at].z[0] : std::numeric_limits<double>::quiet_NaN();
  }
  /// The entries and stamps of component i's samples (N of each).
  const RootSet* roots(int i) const { return roots_.data() + index(i, 0); }
  const std::uint32_t* stamps(int i) const { return stamp_.data() + index(i, 0); }
  void put(int i, Eigen::Index n, std::uint32_t version, const RootSet& roots) {
    const std::size_t at = index(i, n);
    roots_[at] = roots;
    stamp_[at] = version;
  }

 private:
  std::size_t index(int i, Eigen::Index n) const {
    return static_cast<std::size_t>(i) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(n);
  }

  Eigen::Index n_ = 0;
  std::vector<RootSet> roots_;
  std::vector<std::uint32_t> stamp_;
};

/// Samples with a non-zero posterior, per component (the M-step's sparse loops).
using ActiveSets = std::vector<std::vector<Eigen::Index>>;

/// Samples per block of fcm_pass (its scratch holds K of them).
constexpr Eigen::Index kFcmBlock = 64;

/// One pass of fuzzy C-means (m = 2) over N samples at (x0[n], x1[n]) with K centres (cx, cy):
/// the memberships u_in = (1 / max(d_in^2, 1e-12)) / sum_j (1 / max(d_jn^2, 1e-12)) go to w (K x N,
/// column-major) unless w is null; sum_n u_in^2 x_n and sum_n u_in^2 are added to (sx, sy) and
/// mass unless sx is null. The
/// sum over j runs in index order and the sums over n in sample order, as one sample at a time,
/// component by component would compute them. `scratch` holds K kFcmBlock values. Cloned by CPU
/// (inklearn/simd/clones.hpp) with the same bits on every CPU (-ffp-contract=off in init.cpp's
/// flags).
void fcm_pass(const double* x0, const double* x1, Eigen::Index N, int K, const double* cx, const double* cy, double* w,
              double* sx, double* sy, double* mass, double* scratch);

/// The E-step's pass of component k over N samples at (x0[n], x1[n]): a LINEAR component's log
/// term log_norm + max(-maha / 2, kLogFloor) into term; a CURVED one's local coordinates into
/// (y1, y2) and the upper bound of its log term (EStep's curved_bound) into term. Cloned by CPU
/// with the same bits on every CPU, the same as one sample at a time (-ffp-contract=off).
void estep_terms(const double* x0, const double* x1, Eigen::Index N, const Work& k, double log_roots, double* term,
                 double* y1, double* y2);

/// The E-step's exponentials over N samples of K components: for the log terms lw (K rows of N)
/// and each sample's best term best[n], e = e^(lw - best) (simd::exp_nonpositive: exactly 1 for
/// the best term) where lw >= best - prune, else 0, sum[n] = the sum of e over the components
/// in index order (in [1, K]) and log_sum[n] its logarithm (simd::log_positive: exactly 0 for a
/// sum of 1). Cloned by CPU with the same bits on every CPU (-ffp-contract=off).
void estep_exponentials(const double* lw, int K, Eigen::Index N, const double* best, double prune, double* e,
                        double* sum, double* log_sum);

/// The E-step's pass of component i (in index order from 0) over the N log terms `term` of its
/// samples: a LINEAR component's terms are copied to lw and taken into the running maximum best[n]
/// (-inf at i = 0); a CURVED one's become first[n], first_term[n] where they exceed first_term[n]
/// or first[n] < 0 (-1 at i = 0): the CURVED component of the highest bound, the lowest index
/// among equals. Cloned by CPU with the same bits on every CPU.
void estep_order(const double* term, int i, bool curved, Eigen::Index N, double* lw, double* best, double* first,
                 double* first_term);

/// The E-step's outputs of one component over N samples: lw[n K] = l[n] (unless lw is null) and
/// post[n K] = e[n] inv_sum[n] (a row of the K x N column-major matrices lw and post).
void estep_outputs(const double* l, const double* e, const double* inv_sum, int K, Eigen::Index N, double* lw,
                   double* post);

/// The E-step's exact log terms of component k (CURVED) over N samples whose cache entries are
/// of k's curve (stamp = k.version) with a single root: log_norm + log_kernel, the bits of
/// EStep::exact; NaN for the others. Cloned by CPU with the same bits on every CPU.
void cached_log_terms(const RootSet* roots, const std::uint32_t* stamps, Eigen::Index N, const Work& k, double* out);

/// Initial M-step weights (K x N) of the chosen init.
Eigen::MatrixXd initial_weights(const Eigen::Ref<const Eigen::MatrixXd>& X, const Options& o, Rng& rng);

/// Fuzzy memberships (§2.6) from lw; writes u^m into omega and the mixing masses.
void fuzzy_weights(const FuzzyOptions& f, const Eigen::MatrixXd& lw, const std::vector<Work>& comps,
                   Eigen::MatrixXd& omega, Eigen::VectorXd& mixing);

}  // namespace inklearn::curved::detail
