#pragma once
/// \file deviation.hpp
/// Deviation analysis (method.md §5 with the fixes of §10, paper Eqs. 27-29): replaces the
/// width part of a regressed covariance sequence by the stroke width measured on the ink
/// samples, so that the brush (method.md §7) draws the demonstrated width. Works with the output
/// of any regressor (gmr, fgmr). Options and defaults: docs/time-and-deviation.md.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "inklearn/core/types.hpp"

namespace inklearn {

/// Which distance of a sample is its L2.
enum class L2Source : int {
  /// Default (§10): the distance of the sample x_n from the regressed trajectory F: to the
  /// nearest point of F among its steps within `l2_search` of t_n (the sample is then binned at
  /// that point's time), or, with `l2_search` = 0, across the tangent at F(t_n),
  /// |(x_n - F(t_n)) x tangent(t_n)|, F interpolated linearly in time.
  kTrajectory = 0,
  /// The mixture's own L2_n: the distance to the axis of the sample's argmax component.
  kComponent = 1,
};

/// The windowed statistic L2(t) of the samples with |t_n - t| <= window.
enum class WidthStatistic : int {
  kMax = 0,         ///< default: the largest L2_n (best in the prototype, §10)
  kPercentile = 1,  ///< the `percentile`-th percentile (linear interpolation)
  kRms = 2,         ///< sqrt(3 mean L2_n^2): the half-width of a uniform band with that spread
};

/// How the half-width L2(t) becomes the width variance.
enum class WidthConvention : int {
  /// Default (§10): variance L2^2 / 3, so the printed sqrt(3 Sigma) brush draws half-width L2
  /// (a uniform band of half-width h has across-variance h^2 / 3, as GMR's own covariance).
  kConsistent = 0,
  /// Eq. 28 as printed, (L2 / 3)^2 (the 3-sigma rule); the sqrt(3 Sigma) brush then draws only
  /// 0.58 L2.
  kPaper = 1,
};

/// Options of deviation_analysis().
struct DeviationOptions {
  L2Source l2_source = L2Source::kTrajectory;
  /// For kTrajectory: half-width of the time window around t_n searched for the nearest point of
  /// the trajectory, in time units; 0 (default) = across the tangent at F(t_n). A search absorbs
  /// the time encoding's along-track error at corners (on 水 it helps GMR trajectories and hurts
  /// fgmr ones: docs/time-and-deviation.md).
  double l2_search = 0.0;
  WidthStatistic statistic = WidthStatistic::kMax;
  double percentile = 95.0;  ///< for kPercentile, in [0, 100]
  double window = 1.0;       ///< Δ, half-width of the time window, in time units (px of arc length)
  int smoothing = 5;         ///< taps of the moving average of L2(t) (odd; 1 = none)
  WidthConvention convention = WidthConvention::kConsistent;
  /// Default on (§10): the along-track eigenvalue is capped at the new width variance, so the
  /// ellipses are never longer than wide (the literal Eq. 28 keeps it and draws blobs).
  bool cap_along = true;

  /// Reads "l2_source" ("trajectory" | "component"), "l2_search", "statistic" ("max" | "percentile" |
  /// "rms"), "percentile", "window", "smoothing", "width_convention" ("consistent" | "paper")
  /// and "da_cap_along" (boolean) from a JSON object (missing keys keep their defaults).
  /// \throws ConfigError naming the key on an unknown key, a wrong type or a bad value.
  static DeviationOptions from_json(const nlohmann::json& j);
};

/// The result of deviation_analysis().
struct DeviationResult {
  Trajectory trajectory;           ///< the input with its covariances replaced (Eq. 29)
  Eigen::VectorXd half_width;      ///< L2(t) per step, after smoothing, px
  Eigen::VectorXd width_variance;  ///< the new width eigenvalue per step, px^2
  Eigen::VectorXd sample_l2;       ///< the L2 used for each sample
  Eigen::VectorXd sample_time;     ///< the time each sample was binned at (t_n, or its nearest point's)
  int filled_steps = 0;            ///< steps whose window held no sample (nearest window used)
};

/// Deviation analysis of one stroke. Per step t: Sigma_t = R D R^T; the eigenvector most
/// orthogonal to the trajectory tangent is the width direction (for an isotropic Sigma_t the
/// tangent frame is used); its eigenvalue becomes the width variance of L2(t); the other is
/// capped at it when `cap_along`.
/// \param trajectory regression output: T >= 1 steps, non-decreasing time, 2-D positions and one
///   2 x 2 covariance per step.
/// \param samples N x 2 ink samples; \param time their t_n (same units as trajectory.time);
/// \param l2 their L2_n from the mixture (used for L2Source::kComponent; may be empty otherwise).
/// \throws DataError on inconsistent sizes, non-finite values, no samples or decreasing time;
///   ConfigError on bad options.
DeviationResult deviation_analysis(const Trajectory& trajectory, const Eigen::Ref<const Eigen::MatrixXd>& samples,
                                   const Eigen::Ref<const Eigen::VectorXd>& time,
                                   const Eigen::Ref<const Eigen::VectorXd>& l2, const DeviationOptions& options = {});

}  // namespace inklearn
