// The figures of a character run (figures/*.png): the paper's Fig. 4 (time encoding and the
// regression), Fig. 6 (x and y against time per stroke), Fig. 7 (new start and end points by
// one-point perspective and the generalised character), the mixture components (Fig. 2) and the
// EM log-likelihood traces (Fig. 3).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "inklearn/host/plot.hpp"
#include "inklearn/host/plot_mixture.hpp"
#include "pipelines/character/character.hpp"

namespace inklearn::host::character {
namespace {

using plot::Color, plot::kBlack, plot::kGray, plot::kLightGray, plot::kBlue, plot::kVermilion, plot::kGreen,
    plot::kPurple;

// The label in ASCII for the figure titles (the figure font has no CJK glyphs): "U+6C34".
std::string ascii_label(const std::string& label) {
  if (std::all_of(label.begin(), label.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; }))
    return label;
  const auto* b = reinterpret_cast<const unsigned char*>(label.data());
  const int extra = b[0] >= 0xF0 ? 3 : b[0] >= 0xE0 ? 2 : 1;  // continuation bytes
  long cp = b[0] & (0x3F >> extra);
  for (int i = 1; i <= extra && i < static_cast<int>(label.size()); ++i) cp = (cp << 6) | (b[i] & 0x3F);
  char buf[16];
  std::snprintf(buf, sizeof(buf), "U+%04lX", cp);
  return buf;
}

plot::Figure image_figure(const Options& o, const CharacterResult& r, const std::string& title) {
  plot::Figure fig(o.figure_width, o.figure_height);
  fig.set_title(ascii_label(o.label) + ": " + title);
  fig.set_labels("u (column, px)", "v (row, px)");
  fig.set_equal_aspect(true);
  fig.set_y_down(true);
  Eigen::MatrixXd frame(5, 2);  // the canvas, so every figure shows the whole image
  const double w = r.demonstration.width - 0.5, h = r.demonstration.height - 0.5;
  frame << -0.5, -0.5, w, -0.5, w, h, -0.5, h, -0.5, -0.5;
  fig.add_line(frame, kLightGray, 1.0, "");
  return fig;
}

Eigen::Vector2d at(const Eigen::MatrixXd& m, Eigen::Index i) { return m.row(i).transpose(); }

// Fig. 4: samples coloured by their time, arrows in the direction of time, the regression mean
// and its covariance band (sqrt(3) sigma: the extent the brush draws).
void time_encoding_figure(const CharacterResult& r, const Options& o, const std::filesystem::path& file) {
  plot::Figure fig = image_figure(o, r, "time-encoded samples (colour: time, dark = start) and the regression");
  for (std::size_t i = 0; i < r.strokes.size(); ++i) {
    const StrokeResult& s = r.strokes[i];
    const bool first = i == 0;
    fig.add_ellipse_band(s.regression.position, s.regression.covariance, std::sqrt(3.0), kPurple, 0.25,
                         first ? "regression covariance (sqrt(3) sigma)" : "");
    std::vector<Color> colours;
    const double duration = std::max(s.time.diagnostics.duration, 1e-12);
    for (Eigen::Index n = 0; n < s.time.time.size(); ++n)
      colours.push_back(plot::sequential(s.time.time[n] / duration));
    fig.add_points(s.stroke.samples, colours, 1.2, first ? "samples (time)" : "");
    fig.add_line(s.regression.position, kBlack, 1.5, first ? "regression mean" : "");
    const Trajectory& g = s.regression;
    const double every = std::max(12.0, s.time.diagnostics.duration / 6.0);
    for (double t = 0.5 * every; t < g.time[g.steps() - 1]; t += every) {
      const auto k = std::min<Eigen::Index>(
          g.steps() - 2, std::lower_bound(g.time.data(), g.time.data() + g.steps(), t) - g.time.data());
      const Eigen::Vector2d d = at(g.position, k + 1) - at(g.position, k);
      if (d.norm() > 1e-9)
        fig.add_arrow(at(g.position, k), at(g.position, k) + 9.0 * d.normalized(), kBlack, 1.5,
                      first && t == 0.5 * every ? "direction of time" : "");
    }
  }
  fig.save_png(file);
}

Eigen::MatrixXd against_time(const Eigen::VectorXd& t, const Eigen::MatrixXd& xy, int dim) {
  Eigen::MatrixXd m(t.size(), 2);
  m << t, xy.col(dim);
  return m;
}

// Fig. 6: per stroke, u(t) and v(t): samples, learnt trajectory, DMP reproduction and the
// generalised writing.
void time_series_figure(const CharacterResult& r, const Options& o, const std::filesystem::path& file) {
  std::vector<plot::Figure> panels;
  for (const auto& s : r.strokes)
    for (int dim = 0; dim < 2; ++dim) {
      plot::Figure fig(std::max(300, o.figure_width / 2), std::max(220, o.figure_height / 3));
      fig.set_title("stroke " + std::to_string(s.index + 1) + ": " + (dim == 0 ? "u" : "v") + " against time");
      fig.set_labels("t (px of arc length)", dim == 0 ? "u (px)" : "v (px)");
      fig.add_points(against_time(s.time.time, s.stroke.samples, dim), {kLightGray}, 1.0, "samples");
      fig.add_line(against_time(s.learnt.time, s.learnt.position, dim), kBlue, 2.5, "learnt");
      fig.add_line(against_time(s.reproduction.time, s.reproduction.position, dim), kVermilion, 1.5, "DMP reproduction",
                   plot::LineStyle::kDashed);
      fig.add_line(against_time(s.generalised.time, s.generalised.position, dim), kGreen, 1.5, "DMP generalised");
      panels.push_back(std::move(fig));
    }
  plot::save_png_grid(panels, 2, file);
}

// Fig. 7: the one-point perspective construction (centre, lines to the old start and end points,
// the new ones on them) and the generalised character.
void generalisation_figure(const CharacterResult& r, const Options& o, const std::filesystem::path& file) {
  char title[96];
  std::snprintf(title, sizeof(title), "generalisation: size x %g about the centre, time x %g", o.scale, o.time_scale);
  plot::Figure fig = image_figure(o, r, title);
  for (std::size_t i = 0; i < r.strokes.size(); ++i) {
    const StrokeResult& s = r.strokes[i];
    const bool first = i == 0;
    const Eigen::Vector2d start = at(s.learnt.position, 0), end = at(s.learnt.position, s.learnt.steps() - 1);
    for (const auto& p : {start, end}) {
      Eigen::MatrixXd ray(2, 2);
      ray << r.centre.transpose(), p.transpose();
      fig.add_line(ray, kLightGray, 1.0, "");
    }
    fig.add_line(s.learnt.position, kGray, 2.0, first ? "learnt (demonstration size)" : "");
    fig.add_line(s.generalised.position, kBlue, 2.5, first ? "DMP generalised" : "");
    fig.add_point(start, kGray, 3.0, "");
    fig.add_point(s.new_start, kGreen, 4.0, first ? "new start" : "");
    fig.add_point(s.new_end, kVermilion, 4.0, first ? "new end" : "");
  }
  fig.add_point(r.centre, kBlack, 4.0, "perspective centre");
  fig.save_png(file);
}

// The strokes' mixtures: samples coloured by component, each axis (curved: solid, straight:
// dashed) with bands of 1 and 3 sigma across it.
void components_figure(const CharacterResult& r, const Options& o, const std::filesystem::path& file) {
  int total = 0, curved = 0;
  for (const auto& s : r.strokes)
    for (const auto& c : s.fit.mixture.components()) {
      ++total;
      curved += c.type == AxisType::kCurved;
    }
  plot::Figure fig = image_figure(
      o, r,
      std::to_string(total) + " components (" + std::to_string(curved) + " curved), 1 and 3 sigma across each axis");
  int colour = 0;
  for (const auto& s : r.strokes) {
    plot::add_mixture(fig, s.fit.mixture, s.stroke.samples, s.fit.axes, colour, 1.0);
    colour += s.fit.mixture.size();
  }
  plot::add_mixture_legend(fig);
  fig.save_png(file);
}

// The paper's Fig. 3: every stroke fit's log-likelihood per iteration (per sample, so strokes
// of different sizes share the axis).
void em_trace_figure(const CharacterResult& r, const Options& o, const std::filesystem::path& file) {
  std::vector<plot::Trace> traces;
  for (const auto& s : r.strokes)
    traces.push_back(plot::fit_trace(s.fit, s.stroke.samples.rows(),
                                     "stroke " + std::to_string(s.index + 1) +
                                         " (K = " + std::to_string(s.fit.mixture.size()) + ", " +
                                         std::to_string(s.fit.log_likelihood_trace.size()) + " iterations)"));
  plot::Figure fig = plot::trace_figure(traces, o.figure_width, std::max(300, o.figure_height * 3 / 4));
  fig.set_title(ascii_label(o.label) + ": log-likelihood per iteration of each stroke's mixture fit");
  fig.save_png(file);
}

}  // namespace

// The strokes as extracted: each stroke's samples in its own colour, its prior trajectory (solid,
// a dot at the start, an arrow at the end) and, where there is stroke data, the prior's medians as
// the em box alone places them (dashed): for a registering extractor, the prior before and after.
void strokes_figure(const CharacterResult& r, const Options& o, const std::filesystem::path& file) {
  plot::Figure fig = image_figure(o, r, "strokes (colour), prior trajectories: placed (dashed), as extracted (solid)");
  const Color palette[] = {kBlue,         kVermilion,     kGreen,         kPurple,
                           {230, 159, 0}, {86, 180, 233}, {240, 228, 66}, {120, 120, 120}};
  for (std::size_t i = 0; i < r.prior_medians.size(); ++i)
    fig.add_line(r.prior_medians[i], kGray, 1.0, i == 0 ? "prior, placed by the em box" : "", plot::LineStyle::kDashed);
  for (std::size_t i = 0; i < r.strokes.size(); ++i) {
    const StrokeResult& s = r.strokes[i];
    const Color c = palette[static_cast<std::size_t>(s.index) % std::size(palette)];
    fig.add_points(s.stroke.samples, {c}, 0.8, "");
    const Eigen::MatrixXd& m = s.stroke.median;
    fig.add_line(m, kBlack, 1.5, i == 0 ? "prior, as extracted (start dot, end arrow)" : "");
    fig.add_point(at(m, 0), kBlack, 3.0, "");
    const Eigen::Index e = m.rows() - 1;
    const Eigen::Vector2d d = at(m, e) - at(m, std::max<Eigen::Index>(0, e - 3));
    if (d.norm() > 1e-9) fig.add_arrow(at(m, e) - 8.0 * d.normalized(), at(m, e), kBlack, 1.5, "");
  }
  fig.save_png(file);
}

void write_figures(const CharacterResult& r, const Options& o, ResultsDir& out) {
  strokes_figure(r, o, out.file("figures/strokes.png"));
  time_encoding_figure(r, o, out.file("figures/time_encoding.png"));
  time_series_figure(r, o, out.file("figures/x_y_time.png"));
  generalisation_figure(r, o, out.file("figures/generalisation.png"));
  components_figure(r, o, out.file("figures/components.png"));
  em_trace_figure(r, o, out.file("figures/em_trace.png"));
}

}  // namespace inklearn::host::character
