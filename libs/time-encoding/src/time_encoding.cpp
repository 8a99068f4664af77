// Time encoding of a stroke (method.md §3 and §10; docs/time-and-deviation.md).
#include "inklearn/time_encoding/time_encoding.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "inklearn/core/errors.hpp"

namespace inklearn {
namespace {

// Samples within this arc-length distance (px) of a border are the ones the continuity offset is
// measured on; when fewer than kMinBorderSamples are that close, the nearest ones are used.
constexpr double kBorderBand = 2.0;
constexpr std::size_t kMinBorderSamples = 6;
// A component's samples have the same foot on the median when their median arc lengths span no
// more than this fraction of the median's length (rounding: the same vertex reached through
// either of its segments, or a sum over the samples).
constexpr double kSameFoot = 1e-9;

/// Bounds of a given duration (time_encoding.duration > 0).
constexpr double kMinDuration = 1e-6, kMaxDuration = 1e6;

// Arc length along the polyline at each of its vertices.
std::vector<double> cumulative_length(const Eigen::Ref<const Eigen::MatrixXd>& median) {
  const Eigen::Index m = median.rows();
  std::vector<double> cumulative(static_cast<std::size_t>(m), 0.0);
  for (Eigen::Index j = 1; j < m; ++j)
    cumulative[static_cast<std::size_t>(j)] =
        cumulative[static_cast<std::size_t>(j - 1)] + (median.row(j) - median.row(j - 1)).norm();
  return cumulative;
}

// The point of the polyline at arc length s (clamped to its ends).
Eigen::Vector2d point_at_arc(const Eigen::Ref<const Eigen::MatrixXd>& median, const std::vector<double>& cumulative,
                             double s) {
  const Eigen::Index m = median.rows();
  if (!(s > 0.0)) return median.row(0).transpose();
  if (s >= cumulative.back()) return median.row(m - 1).transpose();
  const auto j =
      static_cast<Eigen::Index>(std::upper_bound(cumulative.begin(), cumulative.end(), s) - cumulative.begin()) - 1;
  const double len = cumulative[static_cast<std::size_t>(j + 1)] - cumulative[static_cast<std::size_t>(j)];
  const double u = len > 0.0 ? (s - cumulative[static_cast<std::size_t>(j)]) / len : 0.0;
  return (median.row(j) + u * (median.row(j + 1) - median.row(j))).transpose();
}

// Arc length along the polyline (with its cumulative_length) of the foot point of each sample
// (nearest point of the polyline).
Eigen::VectorXd median_arc_length(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                                  const Eigen::Ref<const Eigen::MatrixXd>& median,
                                  const std::vector<double>& cumulative) {
  const Eigen::Index m = median.rows();
  Eigen::VectorXd s(samples.rows());
  for (Eigen::Index n = 0; n < samples.rows(); ++n) {
    const Eigen::Vector2d x = samples.row(n).transpose();
    double best = std::numeric_limits<double>::infinity(), best_s = 0.0;
    for (Eigen::Index j = 0; j + 1 < m; ++j) {
      const Eigen::Vector2d a = median.row(j).transpose(), d = median.row(j + 1).transpose() - a;
      const double len2 = d.squaredNorm();
      const double u = len2 > 0.0 ? std::clamp((x - a).dot(d) / len2, 0.0, 1.0) : 0.0;
      const double dist2 = (a + u * d - x).squaredNorm();
      if (dist2 < best) {
        best = dist2;
        best_s = cumulative[static_cast<std::size_t>(j)] + u * std::sqrt(len2);
      }
    }
    s[n] = best_s;
  }
  return s;
}

// L1 of arbitrary points with respect to one component (the same computation as the mixture's
// own axis coordinates, with the component alone).
Eigen::VectorXd l1_on_component(const Component& k, const Eigen::MatrixXd& points) {
  Component alone = k;
  alone.weight = 1.0;
  return Mixture(2, {alone}).axis_coordinates(points).l1;
}

// The orientation of component k's L1 from the median alone, for a component whose samples all
// have the same foot on it, in [s_lo, s_hi] up to rounding: ink beyond a vertex of the median (the
// pen's overshoot at a corner, or a cap beyond an end). There the covariance of L1 with the arc
// length is rounding noise and its sign a coin toss. The pen leaves such ink towards the median
// after it, so L1 is oriented to increase towards the median's point `reach` after the foot (+1
// when L1 there is above the samples' mean L1, `mean_l`). Ink beyond the median's end has nothing
// after it; the pen comes into it from the median before, so L1 increases away from the point
// `reach` before the foot. +1 when L1 there equals the mean, or when the median has no length.
double foot_sign(const Component& k, const Eigen::Ref<const Eigen::MatrixXd>& median,
                 const std::vector<double>& cumulative, double s_lo, double s_hi, double mean_l, double reach) {
  if (!(cumulative.back() > 0.0)) return 1.0;  // a zero-length median (a dot) has no course to follow
  const bool at_end = !(s_hi < cumulative.back());
  Eigen::MatrixXd point(1, 2);
  point.row(0) = point_at_arc(median, cumulative, at_end ? s_lo - reach : s_hi + reach).transpose();
  const double l1 = l1_on_component(k, point)[0];
  return (at_end ? l1 < mean_l : l1 > mean_l) || l1 == mean_l ? 1.0 : -1.0;
}

double median_of(std::vector<double> v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
}

// The arc-length threshold that best separates the samples of `prev` (below) from those of `next`
// (above): fewest samples on the wrong side; the middle of the best plateau.
double border_arc(const Eigen::VectorXd& s, const std::vector<Eigen::Index>& prev,
                  const std::vector<Eigen::Index>& next) {
  std::vector<std::pair<double, int>> all;
  all.reserve(prev.size() + next.size());
  for (Eigen::Index n : prev) all.emplace_back(s[n], 0);
  for (Eigen::Index n : next) all.emplace_back(s[n], 1);
  std::sort(all.begin(), all.end());
  // cost(i): threshold between all[i-1] and all[i] = #next below + #prev at or above.
  std::size_t cost = prev.size(), best = cost, first = 0, last = 0;
  for (std::size_t i = 1; i <= all.size(); ++i) {
    cost += all[i - 1].second == 1 ? 1 : 0;
    cost -= all[i - 1].second == 0 ? 1 : 0;
    if (cost < best)
      best = cost, first = last = i;
    else if (cost == best)
      last = i;
  }
  auto cut = [&](std::size_t i) {
    if (i == 0) return all.front().first;
    if (i == all.size()) return all.back().first;
    return 0.5 * (all[i - 1].first + all[i].first);
  };
  return 0.5 * (cut(first) + cut(last));
}

// The samples of both components nearest to the border arc length.
Eigen::MatrixXd border_samples(const Eigen::Ref<const Eigen::MatrixXd>& samples, const Eigen::VectorXd& s,
                               double s_border, const std::vector<Eigen::Index>& prev,
                               const std::vector<Eigen::Index>& next) {
  std::vector<std::pair<double, Eigen::Index>> by_distance;
  for (const auto* group : {&prev, &next})
    for (Eigen::Index n : *group) by_distance.emplace_back(std::abs(s[n] - s_border), n);
  const auto near = static_cast<std::size_t>(
      std::count_if(by_distance.begin(), by_distance.end(), [](const auto& d) { return d.first <= kBorderBand; }));
  const std::size_t count = std::min(by_distance.size(), std::max(near, kMinBorderSamples));
  // The `count` nearest, in no particular order (their clocks' differences only go to a median).
  if (count < by_distance.size())
    std::nth_element(by_distance.begin(), by_distance.begin() + static_cast<std::ptrdiff_t>(count), by_distance.end());
  Eigen::MatrixXd out(static_cast<Eigen::Index>(count), 2);
  for (std::size_t i = 0; i < count; ++i) out.row(static_cast<Eigen::Index>(i)) = samples.row(by_distance[i].second);
  return out;
}

void check_inputs(const Eigen::Ref<const Eigen::MatrixXd>& samples, const Eigen::Ref<const Eigen::MatrixXd>& median,
                  const Mixture& mixture, const AxisCoordinates& axes) {
  if (samples.cols() != 2 || samples.rows() == 0)
    throw DataError("time encoding: samples must be a non-empty N x 2 matrix, got " + std::to_string(samples.rows()) +
                    " x " + std::to_string(samples.cols()));
  if (median.cols() != 2 || median.rows() < 2)
    throw DataError("time encoding: the median must have at least 2 points of 2 coordinates");
  if (!samples.allFinite() || !median.allFinite()) throw DataError("time encoding: non-finite samples or median");
  if (mixture.dim() != 2 || mixture.size() == 0)
    throw DataError("time encoding: the mixture must be a non-empty 2-D spatial mixture, got dimension " +
                    std::to_string(mixture.dim()));
  const Eigen::Index n = samples.rows();
  if (axes.component.size() != n || axes.l1.size() != n || axes.l2.size() != n)
    throw DataError("time encoding: axis coordinates are given for " + std::to_string(axes.component.size()) +
                    " samples, the stroke has " + std::to_string(n));
  if (!axes.l1.allFinite()) throw DataError("time encoding: non-finite L1");
  for (Eigen::Index i = 0; i < n; ++i)
    if (axes.component[i] < 0 || axes.component[i] >= mixture.size())
      throw DataError("time encoding: sample " + std::to_string(i) + " is assigned to component " +
                      std::to_string(axes.component[i]) + " of a " + std::to_string(mixture.size()) +
                      "-component mixture");
}

// Principal direction of the samples, oriented from the median's first to its last point.
Eigen::Vector2d principal_direction(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                                    const Eigen::Ref<const Eigen::MatrixXd>& median) {
  const Eigen::MatrixXd centred = samples.rowwise() - samples.colwise().mean();
  const Eigen::Matrix2d cov = centred.transpose() * centred;
  Eigen::Vector2d dir = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvectors().col(1);
  const Eigen::Vector2d chord = (median.row(median.rows() - 1) - median.row(0)).transpose();
  return dir.dot(chord) < 0.0 ? Eigen::Vector2d(-dir) : dir;
}

// encode_time in its steps, on the state they share: the samples of each component, the sign that
// orients its L1 along the stroke, the range [lmin, lmax] of its oriented L1, the start of its
// clock (t = start + oriented L1 - lmin), and the shift and scale of the times.
class Encoder {
 public:
  Encoder(const Eigen::Ref<const Eigen::MatrixXd>& samples, const Eigen::Ref<const Eigen::MatrixXd>& median,
          const Mixture& mixture, const AxisCoordinates& axes, const TimeEncodingOptions& options)
      : samples_(samples),
        median_(median),
        mixture_(mixture),
        axes_(axes),
        options_(options),
        K_(static_cast<std::size_t>(mixture.size())) {}

  TimeEncoding encode() {
    cumulative_ = cumulative_length(median_);
    out_.diagnostics.median_length = cumulative_.back();
    out_.median_arc = median_arc_length(samples_, median_, cumulative_);
    // The samples of each component.
    members_.resize(K_);
    for (Eigen::Index n = 0; n < samples_.rows(); ++n)
      members_[static_cast<std::size_t>(axes_.component[n])].push_back(n);
    order_components(sort_keys());
    measure_l1_ranges();
    start_clocks();
    time_samples();
    fill_timeline();
    return std::move(out_);
  }

 private:
  // Sort key and axis sign per component.
  std::vector<double> sort_keys() {
    const Eigen::VectorXd& s = out_.median_arc;
    std::vector<double> key(K_, 0.0);
    sign_.assign(K_, 1.0);
    const Eigen::Vector2d principal = options_.ordering == ComponentOrdering::kPrincipal
                                          ? principal_direction(samples_, median_)
                                          : Eigen::Vector2d::Zero();
    for (std::size_t k = 0; k < K_; ++k) {
      const auto& idx = members_[k];
      if (idx.empty()) continue;
      if (options_.ordering == ComponentOrdering::kPrincipal) {
        key[k] = principal.dot(mixture_.components()[k].mean.head<2>());
        sign_[k] = mixture_.components()[k].rotation.row(0).dot(principal) < 0.0 ? -1.0 : 1.0;
        continue;
      }
      double mean_s = 0.0, mean_l = 0.0;
      double s_lo = std::numeric_limits<double>::infinity(), s_hi = -s_lo, l_lo = s_lo, l_hi = -s_lo;
      for (Eigen::Index n : idx) {
        mean_s += s[n], mean_l += axes_.l1[n];
        s_lo = std::min(s_lo, s[n]), s_hi = std::max(s_hi, s[n]);
        l_lo = std::min(l_lo, axes_.l1[n]), l_hi = std::max(l_hi, axes_.l1[n]);
      }
      mean_s /= static_cast<double>(idx.size());
      mean_l /= static_cast<double>(idx.size());
      key[k] = mean_s;
      if (s_hi - s_lo <= kSameFoot * std::max(1.0, out_.diagnostics.median_length)) {
        // Every sample has the same foot: orient by the median next to it, half the component's
        // L1 extent (at least kBorderBand) from the foot.
        sign_[k] = foot_sign(mixture_.components()[k], median_, cumulative_, s_lo, s_hi, mean_l,
                             std::max(0.5 * (l_hi - l_lo), kBorderBand));
        continue;
      }
      double cov = 0.0;
      for (Eigen::Index n : idx) cov += (s[n] - mean_s) * (axes_.l1[n] - mean_l);
      sign_[k] = cov < 0.0 ? -1.0 : 1.0;
    }
    return key;
  }

  // The components with samples, by their sort keys.
  void order_components(const std::vector<double>& key) {
    ComponentTimeline& tl = out_.timeline;
    for (std::size_t k = 0; k < K_; ++k)
      if (!members_[k].empty()) tl.order.push_back(static_cast<int>(k));
    std::stable_sort(tl.order.begin(), tl.order.end(),
                     [&](int a, int b) { return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)]; });
  }

  // Oriented L1 range per component.
  void measure_l1_ranges() {
    lmin_.assign(K_, 0.0);
    lmax_.assign(K_, 0.0);
    for (int k : out_.timeline.order) {
      const auto kk = static_cast<std::size_t>(k);
      lmin_[kk] = std::numeric_limits<double>::infinity();
      lmax_[kk] = -std::numeric_limits<double>::infinity();
      for (Eigen::Index n : members_[kk]) {
        lmin_[kk] = std::min(lmin_[kk], sign_[kk] * axes_.l1[n]);
        lmax_[kk] = std::max(lmax_[kk], sign_[kk] * axes_.l1[n]);
      }
    }
  }

  // Start of each component's clock: t = start + (oriented L1 - lmin).
  void start_clocks() {
    const Eigen::VectorXd& s = out_.median_arc;
    const std::vector<int>& order = out_.timeline.order;
    start_.assign(K_, 0.0);
    for (std::size_t i = 1; i < order.size(); ++i) {
      const auto a = static_cast<std::size_t>(order[i - 1]), b = static_cast<std::size_t>(order[i]);
      const Eigen::MatrixXd border =
          border_samples(samples_, s, border_arc(s, members_[a], members_[b]), members_[a], members_[b]);
      const Eigen::VectorXd la = l1_on_component(mixture_.components()[a], border);
      const Eigen::VectorXd lb = l1_on_component(mixture_.components()[b], border);
      std::vector<double> gap(static_cast<std::size_t>(border.rows()));
      for (Eigen::Index r = 0; r < border.rows(); ++r)
        gap[static_cast<std::size_t>(r)] = (start_[a] + sign_[a] * la[r] - lmin_[a]) - (sign_[b] * lb[r] - lmin_[b]);
      const double continuous = median_of(gap);
      switch (options_.offsets) {
        case TimeOffsets::kContinuous:
          start_[b] = continuous;
          break;
        case TimeOffsets::kCumulative:
          start_[b] = start_[a] + lmax_[a] - lmin_[a];
          break;
        case TimeOffsets::kPaper:
          start_[b] = lmax_[a];
          break;
      }
      out_.diagnostics.border_jump.push_back(continuous - start_[b]);
    }
  }

  // Per-sample time, shifted so the earliest sample is at 0, then optionally normalised.
  void time_samples() {
    out_.time.resize(samples_.rows());
    for (int k : out_.timeline.order) {
      const auto kk = static_cast<std::size_t>(k);
      for (Eigen::Index n : members_[kk]) out_.time[n] = start_[kk] + sign_[kk] * axes_.l1[n] - lmin_[kk];
    }
    shift_ = out_.time.minCoeff();
    out_.time.array() -= shift_;
    const double raw_duration = out_.time.maxCoeff();
    scale_ = options_.duration > 0.0 && raw_duration > 0.0 ? options_.duration / raw_duration : 1.0;
    out_.time *= scale_;
    for (double& jump : out_.diagnostics.border_jump) jump *= scale_;
    out_.diagnostics.duration = out_.time.maxCoeff();
  }

  // Per component: interval, L1 origin, direction and the time marginal; the samples per component.
  void fill_timeline() {
    ComponentTimeline& tl = out_.timeline;
    tl.start.assign(K_, 0.0);
    tl.span.assign(K_, 0.0);
    tl.l1_origin.assign(K_, 0.0);
    tl.direction.assign(K_, 1.0);
    tl.time_mean.assign(K_, 0.0);
    tl.time_var.assign(K_, options_.min_time_var * scale_ * scale_);
    out_.diagnostics.samples_per_component.assign(K_, 0);
    for (std::size_t k = 0; k < K_; ++k) {
      const auto& idx = members_[k];
      out_.diagnostics.samples_per_component[k] = static_cast<int>(idx.size());
      if (idx.empty()) {
        ++out_.diagnostics.empty_components;
        continue;
      }
      tl.start[k] = (start_[k] - shift_) * scale_;
      tl.span[k] = (lmax_[k] - lmin_[k]) * scale_;
      tl.l1_origin[k] = sign_[k] * lmin_[k];
      tl.direction[k] = sign_[k] / scale_;
      double mean = 0.0, var = 0.0;
      for (Eigen::Index n : idx) mean += out_.time[n];
      mean /= static_cast<double>(idx.size());
      for (Eigen::Index n : idx) var += (out_.time[n] - mean) * (out_.time[n] - mean);
      tl.time_mean[k] = mean;
      tl.time_var[k] = std::max(var / static_cast<double>(idx.size()), options_.min_time_var * scale_ * scale_);
    }
  }

  const Eigen::Ref<const Eigen::MatrixXd>& samples_;
  const Eigen::Ref<const Eigen::MatrixXd>& median_;
  const Mixture& mixture_;
  const AxisCoordinates& axes_;
  const TimeEncodingOptions& options_;
  const std::size_t K_;
  TimeEncoding out_;
  std::vector<std::vector<Eigen::Index>> members_;
  std::vector<double> cumulative_;  // the median's arc length at each of its vertices
  std::vector<double> sign_, lmin_, lmax_, start_;
  double shift_ = 0.0, scale_ = 1.0;
};

}  // namespace

TimeEncodingOptions TimeEncodingOptions::from_json(const nlohmann::json& j) {
  TimeEncodingOptions o;
  if (j.is_null()) return o;
  if (!j.is_object()) throw ConfigError("time encoding options must be a JSON object");
  for (const auto& [key, value] : j.items()) {
    const std::string where = "time encoding option '" + key + "'";
    if (key == "ordering") {
      const std::string v = value.is_string() ? value.get<std::string>() : "";
      if (v == "median")
        o.ordering = ComponentOrdering::kMedian;
      else if (v == "principal")
        o.ordering = ComponentOrdering::kPrincipal;
      else
        throw ConfigError(where + " must be \"median\" or \"principal\", got " + value.dump());
    } else if (key == "time_offsets") {
      const std::string v = value.is_string() ? value.get<std::string>() : "";
      if (v == "continuous")
        o.offsets = TimeOffsets::kContinuous;
      else if (v == "cumulative")
        o.offsets = TimeOffsets::kCumulative;
      else if (v == "paper")
        o.offsets = TimeOffsets::kPaper;
      else
        throw ConfigError(where + " must be \"continuous\", \"cumulative\" or \"paper\", got " + value.dump());
    } else if (key == "duration" || key == "min_time_var") {
      if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0.0)
        throw ConfigError(where + " must be a finite number >= 0, got " + value.dump());
      const double v = value.get<double>();
      // A duration far from the arc lengths it rescales (px) leaves the time variances below
      // rounding or the regression's query count beyond any use.
      if (key == "duration" && v != 0.0 && !(v >= kMinDuration && v <= kMaxDuration))
        throw ConfigError(where + " must be 0 (time in px of arc length) or within [1e-6, 1e6], got " + value.dump());
      (key == "duration" ? o.duration : o.min_time_var) = v;
    } else {
      throw ConfigError("unknown " + where + " (known: ordering, time_offsets, duration, min_time_var)");
    }
  }
  return o;
}

TimeEncoding encode_time(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                         const Eigen::Ref<const Eigen::MatrixXd>& median, const Mixture& mixture,
                         const AxisCoordinates& axes, const TimeEncodingOptions& options) {
  check_inputs(samples, median, mixture, axes);
  return Encoder(samples, median, mixture, axes, options).encode();
}

Mixture joint_time_mixture(const Mixture& spatial, const ComponentTimeline& timeline) {
  if (spatial.dim() != 2) throw DataError("joint time mixture: the spatial mixture must be 2-D");
  const auto K = static_cast<std::size_t>(spatial.size());
  for (const auto* v : {&timeline.start, &timeline.span, &timeline.l1_origin, &timeline.direction, &timeline.time_mean,
                        &timeline.time_var})
    if (v->size() != K)
      throw DataError("joint time mixture: the timeline describes " + std::to_string(v->size()) +
                      " components, the mixture has " + std::to_string(K));
  if (timeline.order.empty()) throw DataError("joint time mixture: no component has samples (empty order)");
  std::vector<bool> present(K, false);
  double total = 0.0;
  for (int k : timeline.order) {
    if (k < 0 || static_cast<std::size_t>(k) >= K || present[static_cast<std::size_t>(k)])
      throw DataError("joint time mixture: bad or repeated component " + std::to_string(k) + " in the order");
    present[static_cast<std::size_t>(k)] = true;
    total += spatial[k].weight;
  }
  if (!(total > 0.0)) throw DataError("joint time mixture: the ordered components have zero total weight");
  std::vector<Component> comps;
  for (std::size_t k = 0; k < K; ++k) {
    const Component& c = spatial.components()[k];
    if (!(timeline.time_var[k] > 0.0))
      throw DataError("joint time mixture: component " + std::to_string(k) + " has time variance <= 0");
    Eigen::Vector3d mean(timeline.time_mean[k], c.mean[0], c.mean[1]);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    cov(0, 0) = timeline.time_var[k];
    const Eigen::Matrix2d spatial_cov =
        c.rotation.transpose() * Eigen::Vector2d(c.sigma1, c.sigma2).asDiagonal() * c.rotation;
    cov.block<2, 2>(1, 1) = 0.5 * (spatial_cov + spatial_cov.transpose());
    Component j = Mixture::linear_component(present[k] ? c.weight / total : 0.0, mean, cov);
    j.translation = c.translation;
    j.rotation = c.rotation;
    j.curvature = c.curvature;
    j.offset = c.offset;
    j.sigma1 = c.sigma1;
    j.sigma2 = c.sigma2;
    comps.push_back(std::move(j));
  }
  return Mixture(3, std::move(comps));
}

}  // namespace inklearn
