#pragma once
/// \file curved_em.hpp
/// The EM engine for generalised mixtures of LINEAR and CURVED (active-curve-axis) components in
/// two dimensions, with the optional fuzzy C-means phase of FGMM (method.md §2). It is the
/// reusable building block behind the `acagmm`, `fgmm` and `fgmm-ceres` plugins; every RECON or
/// DECISION item of method.md §2 is a named field of Options with the documented default.
///
/// One iteration: E-step on the current parameters (log domain; component terms whose cheap
/// upper bound lies `prune_log` below the sample's best term are skipped), convergence test,
/// then the M-step of §2.4 (weights, weighted PCA, parabola least squares, degenerate rule §2.5,
/// second moments on the updated axis, regularisation, empty components). The returned mixture
/// is the best-likelihood one (§2.7). See docs/curved-mixtures.md.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "inklearn/core/curve_axis.hpp"
#include "inklearn/core/kinds/mixture_model.hpp"
#include "inklearn/core/mixture.hpp"
#include "inklearn/core/params.hpp"

namespace inklearn::curved {

/// Initial partition (method.md §2.2).
enum class Init : int {
  kKMeansPlusPlus = 0,  ///< k-means++ seeding, Lloyd, best SSE of `kmeans_restarts` (default)
  kChunks = 1,          ///< deterministic: K equal-count chunks along the first principal axis
  kFcm = 2,             ///< fuzzy C-means (m = 2) from k-means++ seeds; M-step weights u^2
};
/// Which weights the PCA and parabola fit (M-step steps 2-4) use.
enum class LsfmAssignment : int { kSoft = 0, kHard = 1 };
/// Weights of the projection roots in the second moments (§2.4.6).
enum class RootWeights : int {
  kJoint = 0,          ///< r_nj from the joint term exp(-l1^2/2S1 - l2^2/2S2) (default)
  kPerCoordinate = 1,  ///< the paper's p(l_sj | 0, S_s) per coordinate
};
/// The degenerate rule of §2.5.
enum class CurvatureTest : int {
  kScaleFree = 0,  ///< kappa = |c| * 2 sqrt(lambda_major) >= kappa_min (default)
  kAbsolute = 1,   ///< |c| >= epsilon (the paper's literal rule, unit 1/px)
};
/// What happens to a component whose weight collapses (W < 3 or alpha < 1e-4).
enum class EmptyPolicy : int {
  kReseed = 0,  ///< restart it at the worst-explained sample with the global covariance / K
  kDrop = 1,    ///< remove it (K decreases)
};
/// The fuzzy dissimilarity d_in of §2.6.
enum class Dissimilarity : int {
  kProbability = 0,  ///< d = 1 / (alpha p): memberships = softmax(log(alpha p) * e)
  kNegLog = 1,       ///< d = -log(alpha p) (Tran & Wagner); needs alpha p < 1 (sigma floor)
  kDistance = 2,     ///< d = squared axis Mahalanobis distance (l1^2/S1 + l2^2/S2), no weights
};
/// The exponent convention of the FCM membership u_in = 1 / sum_k (d_in / d_kn)^e.
enum class FuzzyExponent : int {
  kInverse = 0,        ///< e = 1 / (m - 1)
  kDoubleInverse = 1,  ///< e = 2 / (m - 1) (d read as a distance, not a squared one)
};
/// When the fuzzy phase hands over to plain EM.
enum class FuzzySchedule : int {
  kUntilTol = 0,  ///< when the relative log-likelihood change falls below `switch_tol`
  kFixed = 1,     ///< after `iterations` fuzzy iterations
  kOnly = 2,      ///< never: fuzzy iterations to the final tol (the fuzzy fixed point, not EM's)
};
/// Mixing weights during the fuzzy phase.
enum class FuzzyMixing : int {
  kPowered = 0,  ///< alpha_i proportional to sum_n u_in^m (default)
  kPlain = 1,    ///< alpha_i proportional to sum_n u_in (the student code)
};

/// The fuzzy C-means phase of FGMM (method.md §2.6).
struct FuzzyOptions {
  bool enabled = false;
  double m = 1.5;  ///< degree of fuzziness, > 1
  FuzzyExponent exponent = FuzzyExponent::kInverse;
  Dissimilarity dissimilarity = Dissimilarity::kProbability;
  FuzzySchedule schedule = FuzzySchedule::kUntilTol;
  double switch_tol = 1e-3;  ///< kUntilTol: relative logL change that ends the fuzzy phase
  int iterations = 10;       ///< kFixed: number of fuzzy iterations
  FuzzyMixing mixing = FuzzyMixing::kPowered;
};

/// Every option of the engine. Defaults are method.md's.
struct Options {
  int components = 1;       ///< K
  int max_iter = 300;       ///< iterations (E + M) per EM run
  double tol = 1e-6;        ///< relative log-likelihood change that ends EM
  std::uint64_t seed = 1;   ///< all randomness (k-means++) derives from it
  double reg_covar = 1e-6;  ///< added to the diagonal of every LINEAR covariance (px^2)
  Init init = Init::kKMeansPlusPlus;
  int kmeans_restarts = 10;  ///< k-means++ restarts, lowest SSE kept (parameter `n_init`)
  curve::ProjectionRule projection = curve::ProjectionRule::kMinima;
  LsfmAssignment lsfm_assignment = LsfmAssignment::kSoft;
  RootWeights root_weights = RootWeights::kJoint;
  CurvatureTest curvature_test = CurvatureTest::kScaleFree;
  double kappa_min = 0.05;   ///< kScaleFree threshold
  double epsilon = 1e-3;     ///< kAbsolute threshold (1/px)
  int hysteresis = 2;        ///< consecutive M-steps the test must disagree before a type switch
  bool curved = true;        ///< false: every component stays LINEAR (plain GMM EM)
  double sigma_min2 = 0.25;  ///< floor of sigma1, sigma2 and of LINEAR eigenvalues (px^2, §10)
  EmptyPolicy empty_policy = EmptyPolicy::kReseed;
  int patience = 5;         ///< stop after this many consecutive logL decreases (§2.7)
  double prune_log = 20.0;  ///< skip terms whose bound is this far below the best (nats)
  /// Generalised-EM safeguard: in every M-step after the first, a CURVED component that stays
  /// CURVED keeps its previous frame and parabola (sigma1, sigma2 re-estimated on the current
  /// weights about them) when they give a higher weighted log-density sum_n w_n log p_i(x_n) than
  /// the new ones. Type switches and LINEAR components are not guarded. Off by default.
  bool m_step_guard = false;
  FuzzyOptions fuzzy;
};

/// The outcome of one EM run.
struct Result {
  Mixture mixture;                        ///< best-likelihood parameters
  double log_likelihood = 0.0;            ///< of `mixture` under the engine's projection rule
  std::vector<double> trace;              ///< logL of the parameters evaluated at each iteration
  std::vector<double> iteration_seconds;  ///< wall time of each iteration
  int iterations = 0;                     ///< iterations run
  int fuzzy_iterations = 0;               ///< of which in the fuzzy phase
  bool converged = false;                 ///< the tol test was met (not max_iter / patience)
  int reseeds = 0;                        ///< empty components re-seeded
  double init_seconds = 0.0;              ///< time of the initial partition and first M-step
  std::optional<int> guard_kept;          ///< m_step_guard on: component M-steps that kept the previous curve
  AxisCoordinates axes;                   ///< per-sample component, L1, L2 at `mixture`
  int curved_components() const;
  /// Timing, phase lengths and counts as JSON (FitResult::details).
  nlohmann::json details() const;
};

/// Fits a K-component mixture to the rows of X (N x 2). Deterministic for a seed.
/// \throws DataError for D != 2, N == 0, non-finite samples or K > N;
///         ConfigError for invalid options.
Result fit(const Eigen::Ref<const Eigen::MatrixXd>& X, const Options& options);

/// One row of a BIC scan.
struct Candidate {
  int components = 0;
  double bic = 0.0;
  double log_likelihood = 0.0;
  int iterations = 0;
  int curved = 0;
};

/// `components: "auto"`: fits K = k_min..k_max (K <= N) and keeps the lowest BIC.
struct Selection {
  Result best;
  std::vector<Candidate> candidates;
  nlohmann::json details() const;  ///< best.details() plus "bic_per_k"
};
Selection select_components(const Eigen::Ref<const Eigen::MatrixXd>& X, Options options, int k_min, int k_max);

// ---- Building blocks (exposed for fgmm-ceres and the unit tests) ------------------------------

/// Weighted mean and covariance of X with weights w (sum > 0).
struct WeightedMoments {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  double total = 0.0;
};
WeightedMoments weighted_moments(const Eigen::Ref<const Eigen::MatrixXd>& X,
                                 const Eigen::Ref<const Eigen::VectorXd>& w);

/// The PCA frame of a covariance: rows of `rotation` are the eigenvectors, major first, with
/// det = +1 (row 2 = row 1 turned +90 deg). Sign of row 1: along `previous` when given (dot >= 0,
/// keeps L1 from flipping between iterations), else its dominant coordinate is positive
/// (left to right, or top to bottom when |v| > |u|).
struct Frame {
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  double lambda_major = 0.0;
  double lambda_minor = 0.0;
};
Frame principal_frame(const Eigen::Matrix2d& covariance, const Eigen::Vector2d* previous = nullptr);

/// Weighted least squares of y2 = c y1^2 + b (method.md §2.4.4, Eq. 4 with y2 on the left); the
/// 2x2 normal equations are solved by pseudo-inverse (all y1 = 0 gives c = 0).
struct Parabola {
  double c = 0.0;
  double b = 0.0;
};
Parabola fit_parabola(const Eigen::Ref<const Eigen::VectorXd>& y1, const Eigen::Ref<const Eigen::VectorXd>& y2,
                      const Eigen::Ref<const Eigen::VectorXd>& w);

/// Projection of one local point (y1, y2): per-root foot abscissa z, signed arc length l1 and
/// distance l2 (curve::project + curve::arc_length).
struct RootSet {
  int count = 0;
  std::array<double, 3> z{};
  std::array<double, 3> l1{};
  std::array<double, 3> l2{};
};
RootSet project_roots(double c, double b, double y1, double y2, curve::ProjectionRule rule);

/// Second moments (sigma1, sigma2) of weighted samples about the axis (T, Q, c, b) with root
/// weights from the previous variances (method.md §2.4.6), floored at sigma_min2.
struct AxisVariances {
  double sigma1 = 0.0;
  double sigma2 = 0.0;
};
AxisVariances axis_second_moments(const Eigen::Ref<const Eigen::MatrixXd>& X,
                                  const Eigen::Ref<const Eigen::VectorXd>& w, const Component& axis,
                                  double previous_sigma1, double previous_sigma2, curve::ProjectionRule rule,
                                  RootWeights root_weights, double sigma_min2);

/// Fills the derived fields of a CURVED component from T, Q, c, b, sigma1, sigma2:
/// mean = vertex T + Q^T [0, b], covariance = Q^T diag(sigma1, sigma2) Q.
void complete_curved(Component& k);

/// Log-likelihood and axis coordinates of a mixture under a projection rule (the rule-aware
/// counterpart of Mixture::log_likelihood / axis_coordinates; identical for kMinima).
double log_likelihood(const Mixture& m, const Eigen::Ref<const Eigen::MatrixXd>& X, curve::ProjectionRule rule);
AxisCoordinates axis_coordinates(const Mixture& m, const Eigen::Ref<const Eigen::MatrixXd>& X,
                                 curve::ProjectionRule rule);

// ---- Plugin parameters -------------------------------------------------------------------------

/// Parameter rows shared by every curved-axis plugin: the common mixture-model names
/// (components, components_min, components_max, max_iter, tol, seed, reg_covar, init, n_init =
/// k-means restarts as in gmm) and the geometry options (projection, lsfm_assignment, root_weights,
/// curvature_test, kappa_min, epsilon, hysteresis, sigma_min2, empty_components, patience,
/// prune_log, m_step_guard).
extern const ParamSpec kEmParams[21];
/// The fuzzy-phase rows (fuzzy_m, fuzzy_exponent, fuzzy_dissimilarity, fuzzy_schedule,
/// fuzzy_switch_tol, fuzzy_iterations, fuzzy_mixing), defaults = the measured best (§2.6).
extern const ParamSpec kFuzzyParams[7];

/// Concatenates parameter tables into one (for a plugin descriptor):
/// `const auto kParams = join_params(kEmParams, kFuzzyParams, kMyRows);`
template <std::size_t... N>
std::array<ParamSpec, (N + ...)> join_params(const ParamSpec (&... tables)[N]) {
  std::array<ParamSpec, (N + ...)> out{};
  std::size_t at = 0;
  ((std::copy(tables, tables + N, out.begin() + static_cast<std::ptrdiff_t>(at)), at += N), ...);
  return out;
}

/// Reads the Options from validated params (rows of kEmParams, and of kFuzzyParams when
/// `fuzzy` is true). `seed` 0 means `run_seed`. \throws ConfigError for a bad combination
/// (components_min > components_max).
Options options_from_params(const Params& params, bool fuzzy, std::uint64_t run_seed);

/// Fits with the plugin parameters: a fixed K, or the BIC scan for components = "auto".
/// Returns the result and the FitResult details.
struct PluginFit {
  Result result;
  nlohmann::json details;
};
PluginFit fit_with_params(const Eigen::Ref<const Eigen::MatrixXd>& X, const Params& params, bool fuzzy,
                          std::uint64_t run_seed);

/// The FitResult of a plugin fit (mixture, trace, iterations, convergence, axes, details).
inline FitResult to_fit_result(PluginFit fit) {
  FitResult out;
  out.mixture = std::move(fit.result.mixture);
  out.log_likelihood_trace = std::move(fit.result.trace);
  out.iterations = fit.result.iterations;
  out.converged = fit.result.converged;
  out.axes = std::move(fit.result.axes);
  out.details = std::move(fit.details);
  return out;
}

}  // namespace inklearn::curved
