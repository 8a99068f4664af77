#pragma once
/// \file time_encoding.hpp
/// Time encoding of one stroke (method.md §3 with the fixes of §10, paper Eqs. 18-19): turns the
/// axis coordinates (component, L1) that any mixture plugin gives for a stroke's ink samples into
/// a time stamp per sample and the per-component time line used by curved-axis regression
/// (§4.2). The options and their defaults are documented in docs/time-and-deviation.md.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "inklearn/core/mixture.hpp"
#include "inklearn/core/types.hpp"

namespace inklearn {

/// How time encoding orders the components and orients their axes.
enum class ComponentOrdering : int {
  /// Default (§10): each sample is parametrised by the arc length of its foot point on the
  /// stroke's median; components are sorted by the mean of it over their samples, and an axis is
  /// flipped when its L1 decreases along the median (sign of the covariance of L1 with it).
  kMedian = 0,
  /// The literal §3 reading: components sorted by the projection of their means on the samples'
  /// principal direction (oriented from the median's first to its last point), an axis flipped
  /// when its first rotation row points against that direction. Fails on hooks.
  kPrincipal = 1,
};

/// How the time origin of each component after the first is chosen.
enum class TimeOffsets : int {
  /// Default (§10): each component's clock is offset so that, on the samples at its border with
  /// the previous component, it gives the same time as the previous component's clock (t is
  /// continuous across the overlap).
  kContinuous = 0,
  /// The fixed form of Eq. 19 (§3): each component starts where the previous one's span ends
  /// (cumulative spans max L1 - min L1).
  kCumulative = 1,
  /// Eq. 19 as printed: component k starts at max L1 of component k-1 (unshifted).
  kPaper = 2,
};

/// Options of encode_time().
struct TimeEncodingOptions {
  ComponentOrdering ordering = ComponentOrdering::kMedian;
  TimeOffsets offsets = TimeOffsets::kContinuous;
  /// > 0: scale t linearly so the stroke spans [0, duration]; 0: t in pixels of arc length.
  double duration = 0.0;
  /// Floor of each component's time variance, in px^2 of arc length (scaled with t when
  /// `duration` > 0); keeps single-sample components usable by regression.
  double min_time_var = 0.25;

  /// Reads the keys "ordering" ("median" | "principal"), "time_offsets" ("continuous" |
  /// "cumulative" | "paper"), "duration" and "min_time_var" from a JSON object (missing keys keep
  /// their defaults; null is an empty object).
  /// \throws ConfigError naming the key on an unknown key, a wrong type or a bad value.
  static TimeEncodingOptions from_json(const nlohmann::json& j);
};

/// What encode_time() measured besides the result.
struct TimeEncodingDiagnostics {
  double median_length = 0.0;  ///< arc length of the stroke's median polyline, px
  double duration = 0.0;       ///< largest t (after normalisation)
  /// Per border between consecutive components (in `order`): median over the samples at the
  /// border of (previous clock - next clock), in time units. 0 for kContinuous by construction;
  /// the jump that kCumulative / kPaper leave.
  std::vector<double> border_jump;
  std::vector<int> samples_per_component;  ///< indexed by component
  int empty_components = 0;                ///< components without samples (left out of `order`)
};

/// The result of encode_time().
struct TimeEncoding {
  Eigen::VectorXd time;        ///< t_n per sample, min 0
  Eigen::VectorXd median_arc;  ///< arc length of each sample's foot point on the median, px
  /// Per component: order, interval [start, start + span], L1 at its start, direction and the
  /// time marginal (mean, variance of t over its samples). Components without samples are not in
  /// `order` and have start = span = 0, time_mean = 0, time_var = min_time_var. `direction` is
  /// +-1 per unit of time when t is in pixels; with `duration` > 0 its magnitude is the arc
  /// length per unit of time, so L1(t) = l1_origin + direction * (t - start) always holds.
  ComponentTimeline timeline;
  TimeEncodingDiagnostics diagnostics;
};

/// Encodes time for one stroke.
/// \param samples N x 2 ink samples (u = col, v = row).
/// \param median M x 2 prior trajectory (start to end, M >= 2); a zero-length median gives
///   component-index order and +1 directions.
/// \param mixture the stroke's 2-D spatial mixture (any mixture plugin).
/// \param axes its axis coordinates of `samples` (Mixture::axis_coordinates or FitResult::axes).
/// \throws DataError on inconsistent sizes, non-finite input or a mixture that is not 2-D.
TimeEncoding encode_time(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                         const Eigen::Ref<const Eigen::MatrixXd>& median, const Mixture& mixture,
                         const AxisCoordinates& axes, const TimeEncodingOptions& options = {});

/// The joint (t, u, v) mixture that the `fgmr` regressor takes as its model: component k is a
/// LINEAR 3-D Gaussian with weight alpha_k, mean (time_mean_k, mean_k) and block-diagonal
/// covariance diag(time_var_k, Q_k^T diag(sigma1_k, sigma2_k) Q_k), and its axis fields
/// (translation, rotation, curvature, offset, sigma1, sigma2) are those of spatial component k:
/// the (u, v) axis, curved or straight. Components absent from `timeline.order` get weight 0; the
/// others are renormalised.
/// \throws DataError when the timeline does not match the mixture or no component has samples.
Mixture joint_time_mixture(const Mixture& spatial, const ComponentTimeline& timeline);

}  // namespace inklearn
