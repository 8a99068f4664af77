// The executor's figures (figures/executed_*.png): the brush tip's path over the paper coloured by
// its pressure, and every joint's angle and velocity against its limits over time. A rendered
// frame of the arm needs an OpenGL offscreen context, which this build does not use (docs/robot.md).
#include <algorithm>

#include "inklearn/host/plot.hpp"
#include "pipelines/character/character.hpp"

namespace inklearn::host::character {
namespace {

using plot::Color;
using plot::kBlue, plot::kGray, plot::kLightGray, plot::kVermilion;

// Tip on the paper (canvas px, y down) where it touched, coloured by the normal force; the
// commanded path in gray, the travel in the air dashed.
void path_figure(const Execution& e, const Options& o, int width, int height, const std::string& title,
                 const std::filesystem::path& file) {
  const ExecutionResult& r = e.run;
  plot::Figure fig(o.figure_width, o.figure_height);
  fig.set_title(title);
  fig.set_labels("u (column, px; " + plot::tick_label(1e3 * e.metres_per_px, 0.001) + " mm/px)", "v (row, px)");
  fig.set_equal_aspect(true);
  fig.set_y_down(true);
  Eigen::MatrixXd frame(5, 2);
  frame << -0.5, -0.5, width - 0.5, -0.5, width - 0.5, height - 0.5, -0.5, height - 0.5, -0.5, -0.5;
  fig.add_line(frame, kLightGray, 1.0, "");
  fig.add_line(r.target_canvas, kLightGray, 1.0, "commanded path (dashed: in the air)", plot::LineStyle::kDashed);
  const double top = std::max(1e-9, r.pressure.maxCoeff());
  std::vector<Eigen::Index> touching;
  for (Eigen::Index k = 0; k < r.steps(); ++k)
    if (r.contact[k]) touching.push_back(k);
  if (!touching.empty()) {
    Eigen::MatrixXd xy(static_cast<Eigen::Index>(touching.size()), 2);
    std::vector<Color> colours;
    for (std::size_t i = 0; i < touching.size(); ++i) {
      xy.row(static_cast<Eigen::Index>(i)) = r.tip_canvas.row(touching[i]);
      colours.push_back(plot::sequential(r.pressure[touching[i]] / top));
    }
    fig.add_points(xy, colours, 1.5,
                   "brush tip on the paper (colour: force, dark 0 N, yellow " + plot::tick_label(top, 0.01) + " N)");
  }
  fig.save_png(file);
}

Eigen::MatrixXd series(const Eigen::VectorXd& t, const Eigen::VectorXd& y) {
  Eigen::MatrixXd m(t.size(), 2);
  m << t, y;
  return m;
}

Eigen::MatrixXd level(const Eigen::VectorXd& t, double y) {
  Eigen::MatrixXd m(2, 2);
  m << t[0], y, t[t.size() - 1], y;
  return m;
}

// Per joint: angle with its limits (the range used is far inside UR5e's +-2 pi; the plot shows
// the margin in the title) and velocity with +- its limit.
void joints_figure(const Execution& e, const Options& o, const std::filesystem::path& file) {
  const ExecutionResult& r = e.run;
  std::vector<plot::Figure> panels;
  for (Eigen::Index j = 0; j < r.joint_position.cols(); ++j) {
    const std::string name = r.joint_names[static_cast<std::size_t>(j)];
    plot::Figure angle(std::max(300, o.figure_width / 2), std::max(200, o.figure_height / 3));
    const double lo = r.joint_position.col(j).minCoeff(), hi = r.joint_position.col(j).maxCoeff();
    const double margin = std::min(lo - r.joint_limits(j, 0), r.joint_limits(j, 1) - hi);
    angle.set_title(name + " angle (limits " + plot::tick_label(r.joint_limits(j, 0), 0.01) + " .. " +
                    plot::tick_label(r.joint_limits(j, 1), 0.01) + " rad, margin " + plot::tick_label(margin, 0.01) +
                    ")");
    angle.set_labels("t (s)", "rad");
    angle.set_min_y_span(0.05);
    angle.add_line(series(r.time, r.joint_position.col(j)), kBlue, 1.5, "angle");
    panels.push_back(std::move(angle));

    plot::Figure speed(std::max(300, o.figure_width / 2), std::max(200, o.figure_height / 3));
    const double limit = r.velocity_limits[j];
    speed.set_title(name + " velocity (limit +-" + plot::tick_label(limit, 0.01) + " rad/s)");
    speed.set_labels("t (s)", "rad/s");
    speed.add_line(level(r.time, limit), kVermilion, 1.0, "velocity limit", plot::LineStyle::kDashed);
    speed.add_line(level(r.time, -limit), kVermilion, 1.0, "", plot::LineStyle::kDashed);
    speed.add_line(series(r.time, r.joint_velocity.col(j)), kGray, 1.5, "velocity");
    panels.push_back(std::move(speed));
  }
  plot::save_png_grid(panels, 2, file);
}

}  // namespace

void write_execution_figures(const CharacterResult& r, const Options& o, ResultsDir& out) {
  const int w = r.demonstration.width, h = r.demonstration.height;
  path_figure(*r.executed, o, w, h, "the arm's brush tip over the paper", out.file("figures/executed_path.png"));
  joints_figure(*r.executed, o, out.file("figures/executed_joints.png"));
  if (r.executed_generalised)
    path_figure(*r.executed_generalised, o, w, h, "the half-size generalisation written by the arm",
                out.file("figures/executed_generalised_path.png"));
}

}  // namespace inklearn::host::character
