// Figures of a mixture fit (plot_mixture.hpp): components over their samples, and the EM trace.
#include <algorithm>
#include <cmath>

#include "inklearn/core/curve_axis.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/host/plot_mixture.hpp"

namespace inklearn::host::plot {
namespace {

// The colour mixed with black: the outline of a band drawn in the colour over its own samples.
Color darker(Color c) {
  const auto f = [](std::uint8_t v) { return static_cast<std::uint8_t>(v * 0.55); };
  return {f(c.r), f(c.g), f(c.b)};
}

// Rows i0..i1 of a trace as (iteration, value) points, iteration = index + 1.
Eigen::MatrixXd trace_points(const std::vector<double>& values, std::size_t i0, std::size_t i1) {
  Eigen::MatrixXd xy(static_cast<Eigen::Index>(i1 - i0 + 1), 2);
  for (std::size_t i = i0; i <= i1; ++i)
    xy.row(static_cast<Eigen::Index>(i - i0)) << static_cast<double>(i + 1), values[i];
  return xy;
}

}  // namespace

Eigen::MatrixXd AxisBand::outline(double half_width) const {
  const Eigen::Index n = axis.rows();
  Eigen::MatrixXd out(2 * n + 1, 2);
  out.topRows(n) = axis - half_width * normal;
  out.middleRows(n, n) = (axis + half_width * normal).colwise().reverse();
  out.row(2 * n) = out.row(0);
  return out;
}

AxisBand component_axis(const Component& c, double l1_lo, double l1_hi, int points) {
  const int n = std::max(points, 2);
  const bool curved = c.type == AxisType::kCurved;
  const double curvature = curved ? c.curvature : 0.0, offset = curved ? c.offset : 0.0;
  AxisBand band;
  band.axis.resize(n, 2);
  band.normal.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double l = l1_lo + (l1_hi - l1_lo) * i / (n - 1);
    const double z = curved ? curve::abscissa_at_arc_length(curvature, l) : l;
    band.axis.row(i) =
        (c.translation + c.rotation.transpose() * Eigen::Vector2d(z, curvature * z * z + offset)).transpose();
    band.normal.row(i) = (c.rotation.transpose() * Eigen::Vector2d(-2.0 * curvature * z, 1.0).normalized()).transpose();
  }
  return band;
}

void add_mixture(Figure& fig, const Mixture& m, const Eigen::MatrixXd& samples, const AxisCoordinates& axes,
                 int first_colour, double sample_radius) {
  if (m.dim() != 2 || samples.cols() != 2)
    throw DataError("components figure: needs a 2-D mixture and 2-D samples (got " + std::to_string(m.dim()) + "-D, " +
                    std::to_string(samples.cols()) + "-D)");
  const Eigen::Index n = samples.rows();
  if (axes.component.size() != n || axes.l1.size() != n)
    throw DataError("components figure: axis coordinates for " + std::to_string(axes.component.size()) + " of " +
                    std::to_string(n) + " samples");
  std::vector<AxisBand> bands(static_cast<std::size_t>(m.size()));
  for (int k = 0; k < m.size(); ++k) {
    double lo = 0.0, hi = 0.0;
    bool any = false;
    for (Eigen::Index i = 0; i < n; ++i)
      if (axes.component[i] == k) {
        lo = any ? std::min(lo, axes.l1[i]) : axes.l1[i];
        hi = any ? std::max(hi, axes.l1[i]) : axes.l1[i];
        any = true;
      }
    if (any) bands[static_cast<std::size_t>(k)] = component_axis(m[k], lo, hi);
  }
  const auto sigma = [&m](int k) { return std::sqrt(m[k].sigma2); };
  for (int k = 0; k < m.size(); ++k) {  // 3 sigma: a halo under the samples
    const AxisBand& b = bands[static_cast<std::size_t>(k)];
    if (b.axis.rows() > 0)
      fig.add_band(b.axis - 3.0 * sigma(k) * b.normal, b.axis + 3.0 * sigma(k) * b.normal, palette(first_colour + k),
                   0.2, "");
  }
  std::vector<Color> colours;
  colours.reserve(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) colours.push_back(palette(first_colour + axes.component[i]));
  fig.add_points(samples, colours.empty() ? std::vector<Color>{kDarkGray} : colours, sample_radius, "");
  for (int k = 0; k < m.size(); ++k) {  // 1 sigma: an outline over the samples, then the axis
    const AxisBand& b = bands[static_cast<std::size_t>(k)];
    if (b.axis.rows() == 0) continue;
    fig.add_line(b.outline(sigma(k)), darker(palette(first_colour + k)), 1.0, "");
    fig.add_line(b.axis, kBlack, 1.5, "", m[k].type == AxisType::kCurved ? LineStyle::kSolid : LineStyle::kDashed);
  }
}

void add_mixture_legend(Figure& fig) {
  const Eigen::MatrixXd none(0, 2);
  fig.add_line(none, kBlack, 1.5, "curved axis");
  fig.add_line(none, kBlack, 1.5, "straight axis", LineStyle::kDashed);
  fig.add_line(none, darker(palette(0)), 1.0, "1 sigma band");
  fig.add_band(none, none, palette(0), 0.2, "3 sigma band");
}

Trace fit_trace(const FitResult& fit, Eigen::Index samples, std::string label) {
  Trace t;
  t.label = std::move(label);
  const double n = static_cast<double>(std::max<Eigen::Index>(samples, 1));
  for (const double v : fit.log_likelihood_trace) t.mean_log_likelihood.push_back(v / n);
  const nlohmann::json& d = fit.details;
  const int last = static_cast<int>(t.mean_log_likelihood.size()) - 1;
  if (d.is_object() && d.contains("fuzzy_iterations") && d["fuzzy_iterations"].is_number_integer()) {
    const int fuzzy = d["fuzzy_iterations"].get<int>();
    if (fuzzy > 0 && fuzzy < last) t.fuzzy_switch = fuzzy;  // EM ran after it
  }
  if (d.is_object() && d.contains("refined_components") && d["refined_components"].is_number_integer() &&
      d["refined_components"].get<int>() > 0 && d.contains("log_likelihood") && d["log_likelihood"].is_number())
    t.refined = d["log_likelihood"].get<double>() / n;
  return t;
}

Figure trace_figure(const std::vector<Trace>& traces, int width, int height) {
  Figure fig(width, height);
  fig.set_labels("iteration", "mean log-likelihood per sample (nats)");
  fig.set_integer_x(true);
  fig.set_min_y_span(0.01);  // a fit that converges at once is a flat line, not rounding noise
  bool any_switch = false, any_refined = false;
  for (std::size_t i = 0; i < traces.size(); ++i) {
    const Trace& t = traces[i];
    const Color colour = palette(static_cast<int>(i));
    const std::vector<double>& v = t.mean_log_likelihood;
    if (v.empty()) continue;
    const std::size_t last = v.size() - 1, from = t.fuzzy_switch ? static_cast<std::size_t>(*t.fuzzy_switch) : 0;
    if (t.fuzzy_switch) fig.add_line(trace_points(v, 0, from), colour, 2.0, "", LineStyle::kDashed);
    fig.add_line(trace_points(v, from, last), colour, 2.0, t.label);
    if (v.size() == 1) fig.add_point(trace_points(v, 0, 0).row(0).transpose(), colour, 3.0, "");
    if (t.fuzzy_switch) fig.add_point(trace_points(v, from, from).row(0).transpose(), colour, 4.0, "");
    if (t.refined) fig.add_point(Eigen::Vector2d(static_cast<double>(v.size() + 1), *t.refined), kBlack, 4.0, "");
    any_switch = any_switch || t.fuzzy_switch.has_value();
    any_refined = any_refined || t.refined.has_value();
  }
  const Eigen::MatrixXd none(0, 2);
  if (any_switch) {
    fig.add_line(none, kDarkGray, 2.0, "fuzzy phase", LineStyle::kDashed);
    fig.add_points(none, {kDarkGray}, 4.0, "last fuzzy iteration, then EM");
  }
  if (any_refined) fig.add_points(none, {kBlack}, 4.0, "after the Ceres refinement");
  return fig;
}

}  // namespace inklearn::host::plot
