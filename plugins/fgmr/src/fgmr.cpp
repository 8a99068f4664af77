// Plugin "fgmr" (kind regressor): FGMM regression along the components' axes, method.md §4.2 /
// paper Eqs. 25-26, with the §10 fixes (each axis clipped to its own time interval and continued
// along its end tangent; the time-marginal blend weights windowed by the components' intervals).
//
// The model is the joint (t, u, v) mixture of inklearn::joint_time_mixture(spatial, timeline):
// dim 0 holds each component's time marginal N(t; mu_t, var_t), its axis fields the spatial
// axis y2 = c y1^2 + b in the frame y = Q (x - T). For a query t and component i:
//   t_c     = clip(t, start_i, start_i + span_i)
//   s_i(t)  = l1_origin_i + direction_i * (t_c - start_i)
//   z_i     = abscissa_at_arc_length(c_i, s_i)           (z = s for a straight axis)
//   A'_i(t) = Q_i^T (z_i, c_i z_i^2 + b_i) + T_i + (t - t_c) direction_i g_i   (Eq. 25, g_i the
//             unit axis tangent at z_i: beyond its interval the axis continues straight)
//   w'_i(t) = alpha_i k_i(t) / sum_j alpha_j k_j(t)        (Eq. 26), k_i from the `weights` option:
//             N(t; mu_t, var_t) times exp(-d^2 / (2 blend^2)), d = distance of t from the interval
//   F(t)    = sum_i w'_i A'_i(t)
//   S(t)    = sum_i w'_i (S_i(t) + (A'_i - F)(A'_i - F)^T)   (law of total variance)
// with S_i(t) the component's covariance in the axis frame at z_i: sigma1 along the axis tangent
// g_i and sigma2 across it ("axis"), or sigma2 in both directions ("width").
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "inklearn/core/curve_axis.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/regressor.hpp"
#include "inklearn/core/mixture.hpp"
#include "inklearn/core/params.hpp"
#include "inklearn/core/plugin.hpp"

namespace {

using inklearn::ConfigError;
using inklearn::DataError;
using inklearn::ParamSpec;
using inklearn::ParamType;

constexpr ParamSpec kParams[] = {
    {"weights", ParamType::kEnum, "\"windowed\"", 0, 0, "windowed|marginal|interval", false,
     "Blend weights k_i(t) of the components (w'_i = alpha_i k_i / sum): 'marginal' is Eq. 26 as printed, the time "
     "marginal N(t; time_mean_i, time_var_i); 'interval' is 1 inside the component's own time interval with Gaussian "
     "shoulders of standard deviation 'blend' outside it; 'windowed' (default) is their product: the time marginal "
     "picks the best-centred of overlapping components, the window stops a long component from pulling on its "
     "neighbours' stretches (method.md §10, docs/time-and-deviation.md)."},
    {"blend", ParamType::kNumber, "4", 1e-6, 1e6, nullptr, false,
     "Standard deviation of the shoulders of the 'windowed' and 'interval' weights outside a component's time "
     "interval, in time units (px of arc length unless time was normalised); larger values blend neighbouring axes "
     "over a longer stretch."},
    {"extrapolation", ParamType::kEnum, "\"tangent\"", 0, 0, "tangent|clamp|axis", false,
     "Where a component's axis point is for t outside its own time interval: 'tangent' clips the axis to the interval "
     "and continues straight along the end tangent at the same speed (no curling parabola, no standing still); "
     "'clamp' stays at the end point (method.md §10's 'clip each axis to its own time interval'); 'axis' follows the "
     "parabola beyond its data (the literal s = t - start + min L1)."},
    {"covariance", ParamType::kEnum, "\"axis\"", 0, 0, "axis|width", false,
     "Per-component covariance at its axis point: 'axis' is sigma1 along the axis tangent and sigma2 across it (the "
     "component's own covariance carried along the curve; meant to be rescaled by deviation analysis), 'width' is "
     "sigma2 in both directions (a round brush of the component's width, usable without deviation analysis)."},
};

/// One component's geometry and clock, read from the joint mixture and the timeline.
struct Axis {
  double log_alpha = 0.0;
  double time_mean = 0.0, time_var = 1.0;
  double start = 0.0, end = 0.0, l1_origin = 0.0, direction = 1.0;
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  double curvature = 0.0, offset = 0.0, sigma1 = 1.0, sigma2 = 1.0;
};

class Fgmr final : public inklearn::Regressor {
 public:
  explicit Fgmr(const inklearn::Params& p)
      : window_(p.string("weights") != "marginal"),
        marginal_(p.string("weights") != "interval"),
        blend_(p.number("blend")),
        extrapolation_(p.string("extrapolation") == "tangent" ? Extrapolation::kTangent
                       : p.string("extrapolation") == "clamp" ? Extrapolation::kClamp
                                                              : Extrapolation::kAxis),
        axis_covariance_(p.string("covariance") == "axis") {}

 protected:
  inklearn::RegressionResult do_predict(const inklearn::RegressionQuery& q) const override {
    const std::vector<Axis> axes = read_axes(q);
    const Eigen::Index n_q = q.inputs.rows();
    const std::size_t n_k = axes.size();
    inklearn::RegressionResult result;
    result.mean.resize(n_q, 2);
    result.covariance.resize(static_cast<std::size_t>(n_q));
    std::vector<double> log_w(n_k), w(n_k);
    std::vector<Eigen::Vector2d> point(n_k), tangent(n_k);
    for (Eigen::Index i = 0; i < n_q; ++i) {
      const double t = q.inputs(i, 0);
      double top = -std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < n_k; ++k) {
        place(axes[k], t, &point[k], &tangent[k]);
        log_w[k] = log_weight(axes[k], t);
        top = std::max(top, log_w[k]);
      }
      double sum = 0.0;
      for (std::size_t k = 0; k < n_k; ++k) sum += w[k] = std::exp(log_w[k] - top);
      Eigen::Vector2d f = Eigen::Vector2d::Zero();
      for (std::size_t k = 0; k < n_k; ++k) f += (w[k] /= sum) * point[k];
      Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
      for (std::size_t k = 0; k < n_k; ++k) {
        const Eigen::Vector2d& g = tangent[k];
        const Eigen::Vector2d n(-g[1], g[0]), d = point[k] - f;
        const Eigen::Matrix2d own =
            axis_covariance_ ? Eigen::Matrix2d(axes[k].sigma1 * g * g.transpose() + axes[k].sigma2 * n * n.transpose())
                             : Eigen::Matrix2d(axes[k].sigma2 * Eigen::Matrix2d::Identity());
        s += w[k] * (own + d * d.transpose());
      }
      result.mean.row(i) = f.transpose();
      result.covariance[static_cast<std::size_t>(i)] = 0.5 * (s + s.transpose());
    }
    return result;
  }

 private:
  /// The axis point A'_i(t) (Eq. 25) and the unit tangent of the axis there (towards larger L1).
  void place(const Axis& a, double t, Eigen::Vector2d* point, Eigen::Vector2d* tangent) const {
    const double tc = extrapolation_ == Extrapolation::kAxis ? t : std::clamp(t, a.start, a.end);
    const double s = a.l1_origin + a.direction * (tc - a.start);
    const double z = inklearn::curve::abscissa_at_arc_length(a.curvature, s);
    *point = a.rotation.transpose() * Eigen::Vector2d(z, a.curvature * z * z + a.offset) + a.translation;
    *tangent = (a.rotation.transpose() * Eigen::Vector2d(1.0, 2.0 * a.curvature * z)).normalized();
    if (extrapolation_ == Extrapolation::kTangent) *point += (t - tc) * a.direction * *tangent;
  }

  /// log(alpha_i k_i(t)) up to a constant shared by all components.
  double log_weight(const Axis& a, double t) const {
    double lw = a.log_alpha;
    if (window_) {
      const double d = std::max({0.0, a.start - t, t - a.end}) / blend_;
      lw -= 0.5 * d * d;
    }
    if (marginal_) {
      const double d = t - a.time_mean;
      lw -= 0.5 * d * d / a.time_var + 0.5 * std::log(a.time_var);
    }
    return lw;
  }

  /// Checks the query's conventions and reads the ordered components with weight > 0.
  static std::vector<Axis> read_axes(const inklearn::RegressionQuery& q) {
    if (q.timeline == nullptr)
      throw ConfigError(
          "fgmr: the query has no component timeline; fgmr regresses along the components' axes and "
          "needs the ComponentTimeline of time encoding (inklearn::encode_time)");
    const inklearn::Mixture& m = *q.model;
    if (m.dim() != 3 || q.input_dims != std::vector<int>{0} || q.output_dims != std::vector<int>{1, 2})
      throw ConfigError(
          "fgmr: expects the joint (t, u, v) mixture of inklearn::joint_time_mixture with "
          "input_dims {0} (t) and output_dims {1, 2} (u, v); got a " +
          std::to_string(m.dim()) + "-D model with " + std::to_string(q.input_dims.size()) + " input and " +
          std::to_string(q.output_dims.size()) + " output dimensions");
    try {
      m.validate();
    } catch (const inklearn::AlgorithmError& e) {
      throw DataError(std::string("fgmr: the model is not a valid mixture: ") + e.what());
    }
    const inklearn::ComponentTimeline& tl = *q.timeline;
    const auto n_k = static_cast<std::size_t>(m.size());
    for (const auto* v : {&tl.start, &tl.span, &tl.l1_origin, &tl.direction, &tl.time_mean, &tl.time_var})
      if (v->size() != n_k)
        throw DataError("fgmr: the timeline describes " + std::to_string(v->size()) + " components, the model has " +
                        std::to_string(n_k));
    std::vector<Axis> axes;
    for (int k : tl.order) {
      if (k < 0 || static_cast<std::size_t>(k) >= n_k)
        throw DataError("fgmr: the timeline order names component " + std::to_string(k) + " of " + std::to_string(n_k));
      const inklearn::Component& c = m[k];
      check_joint(c, k);
      if (c.weight <= 0.0) continue;
      const auto kk = static_cast<std::size_t>(k);
      Axis a;
      a.log_alpha = std::log(c.weight);
      a.time_mean = c.mean[0];
      a.time_var = c.covariance(0, 0);
      a.start = tl.start[kk];
      a.end = tl.start[kk] + tl.span[kk];
      a.l1_origin = tl.l1_origin[kk];
      a.direction = tl.direction[kk];
      a.translation = c.translation;
      a.rotation = c.rotation;
      a.curvature = c.curvature;
      a.offset = c.offset;
      a.sigma1 = c.sigma1;
      a.sigma2 = c.sigma2;
      if (!std::isfinite(a.start + a.end + a.l1_origin + a.direction) || a.end < a.start)
        throw DataError("fgmr: the timeline of component " + std::to_string(k) + " is not a finite interval");
      axes.push_back(a);
    }
    if (axes.empty()) throw DataError("fgmr: no component of the timeline order has a positive weight");
    return axes;
  }

  /// A component of a joint_time_mixture: time independent of space, spatial block = its axis.
  static void check_joint(const inklearn::Component& c, int k) {
    const Eigen::Matrix2d axis_cov =
        c.rotation.transpose() * Eigen::Vector2d(c.sigma1, c.sigma2).asDiagonal() * c.rotation;
    const double scale = 1.0 + axis_cov.cwiseAbs().maxCoeff();
    if (c.covariance.block(0, 1, 1, 2).cwiseAbs().maxCoeff() > 1e-9 * (scale + c.covariance(0, 0)) ||
        (c.covariance.block(1, 1, 2, 2) - axis_cov).cwiseAbs().maxCoeff() > 1e-6 * scale)
      throw ConfigError("fgmr: component " + std::to_string(k) +
                        " is not a time-augmented spatial component (t correlated with (u, v), or a spatial block "
                        "that is not its axis covariance); build the model with inklearn::joint_time_mixture");
  }

  enum class Extrapolation { kTangent, kClamp, kAxis };

  bool window_;    ///< multiply by the interval window (weights 'windowed', 'interval')
  bool marginal_;  ///< multiply by the time marginal (weights 'windowed', 'marginal')
  double blend_;
  Extrapolation extrapolation_;
  bool axis_covariance_;
};

inklearn::Plugin* create(const inklearn::Params& params) { return new Fgmr(params); }

const inklearn::PluginDescriptor kDescriptor{
    inklearn::kAbiVersion,
    inklearn::PluginKind::kRegressor,
    "fgmr",
    "1.0.0",
    "FGMM regression: the trajectory along each component's (curved) axis, blended over time (mean and covariance "
    "per step)",
    INKLEARN_BUILD_ID,
    kParams,
    std::size(kParams),
    &create,
};

}  // namespace

INKLEARN_PLUGIN(kDescriptor)
