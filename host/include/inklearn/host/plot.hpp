#pragma once
/// \file plot.hpp
/// Small figure module for result PNGs: one set of axes with ticks and labels, polylines, points,
/// translucent bands (a tube of covariance ellipses along a 2-D trajectory, or a band between a
/// lower and an upper curve), scatter plots with a colour per point, arrows and a legend; several
/// figures can be written side by side as one PNG. Drawing uses OpenCV inside the .cpp only.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace inklearn::host::plot {

struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// The figures' named colours: grays for context, the coloured ones from the Okabe-Ito palette.
inline constexpr Color kBlack{0, 0, 0}, kDarkGray{110, 110, 110}, kGray{150, 150, 150}, kLightGray{205, 205, 205},
    kBlue{0, 114, 178}, kVermilion{213, 94, 0}, kGreen{0, 158, 115}, kPurple{204, 121, 167};

/// A qualitative palette (colour-blind safe, Okabe-Ito): index modulo its size.
Color palette(int index);

/// A sequential colour map (viridis: dark blue at 0, green, yellow at 1); `f` is clamped to [0, 1].
Color sequential(double f);

enum class LineStyle { kSolid, kDashed };

class Figure {
 public:
  Figure(int width, int height);

  void set_title(std::string title) { title_ = std::move(title); }
  void set_labels(std::string x_label, std::string y_label);
  /// Equal scale on both axes (for 2-D shapes). Off by default.
  void set_equal_aspect(bool equal) { equal_aspect_ = equal; }
  /// y grows downward, as the rows of an image (u = col, v = row). Off by default (y up).
  void set_y_down(bool down) { y_down_ = down; }
  /// The y range covers at least `span` about the data's centre, so a nearly flat curve is not
  /// stretched to its rounding noise. 0 by default.
  void set_min_y_span(double span) { min_y_span_ = span; }
  /// x ticks at whole numbers only (e.g. iterations). Off by default.
  void set_integer_x(bool integer) { integer_x_ = integer; }

  /// A polyline through the rows of `xy` (N x 2). An empty label keeps it out of the legend.
  void add_line(const Eigen::MatrixXd& xy, Color color, double thickness, std::string label,
                LineStyle style = LineStyle::kSolid);
  /// A marker (filled circle) at `xy`.
  void add_point(const Eigen::Vector2d& xy, Color color, double radius, std::string label);
  /// A scatter plot: a marker at each row of `xy` (N x 2), row i in `colors[i]` (or all in
  /// `colors[0]` when it holds one colour). The legend shows the first colour.
  /// \throws DataError when `colors` is empty or holds neither 1 nor N colours.
  void add_points(const Eigen::MatrixXd& xy, std::vector<Color> colors, double radius, std::string label);
  /// An arrow from `from` to `to` with a head of about 7 pixels.
  void add_arrow(const Eigen::Vector2d& from, const Eigen::Vector2d& to, Color color, double thickness,
                 std::string label);
  /// The union of the n_sigma covariance ellipses centred on the rows of `centres` (N x 2),
  /// drawn with opacity `alpha` (0..1). `covariances` has one 2 x 2 matrix per row.
  void add_ellipse_band(const Eigen::MatrixXd& centres, const std::vector<Eigen::MatrixXd>& covariances, double n_sigma,
                        Color color, double alpha, std::string label);
  /// The area between two curves (each N x 2 rows (x, y)): the polygon along `lower` and back
  /// along `upper` (1-D plots: lower(x) and upper(x); 2-D: the two sides of a band along a curve).
  void add_band(const Eigen::MatrixXd& lower, const Eigen::MatrixXd& upper, Color color, double alpha,
                std::string label);

  /// Renders and writes a PNG. \throws DataError when the file cannot be written.
  void save_png(const std::filesystem::path& file) const;

  /// What has been added, in drawing order (later elements are drawn on top).
  enum class Kind { kLine, kPoint, kEllipses, kBand, kArrow };
  struct Element {
    Kind kind;
    Color color;
    double size = 1.0;  ///< line thickness or marker radius, pixels
    double alpha = 1.0;
    double n_sigma = 1.0;
    LineStyle style = LineStyle::kSolid;
    std::string label;
    Eigen::MatrixXd xy;     ///< line / centres / points / lower / arrow (from, to)
    Eigen::MatrixXd upper;  ///< band upper curve
    std::vector<Eigen::MatrixXd> covariances;
    std::vector<Color> colors;  ///< kPoint: one per row of xy, or empty (all in `color`)
  };
  const std::vector<Element>& elements() const { return elements_; }

 private:
  friend struct FigureRenderer;
  int width_;
  int height_;
  std::string title_, x_label_, y_label_;
  bool equal_aspect_ = false;
  bool y_down_ = false;
  double min_y_span_ = 0.0;
  bool integer_x_ = false;
  std::vector<Element> elements_;
};

/// Writes `panels` as one PNG, `columns` per row (left to right, then top to bottom), each panel
/// in a cell the size of the largest one. \throws DataError when `panels` is empty, `columns` < 1
/// or the file cannot be written.
void save_png_grid(const std::vector<Figure>& panels, int columns, const std::filesystem::path& file);

/// "Nice" tick positions covering [lo, hi]: about `target` steps of 1, 2 or 5 times a power of ten,
/// and at least `min_step` (e.g. 1 for whole numbers).
std::vector<double> nice_ticks(double lo, double hi, int target = 6, double min_step = 0.0);

/// The text of the tick at `value` on an axis with ticks `step` apart: as many decimals as the step
/// needs ("0.5", "-2.9397", "150"); "%g" beyond 1e6, below 1e-4 or without a step (0); -0 is "0".
std::string tick_label(double value, double step);

}  // namespace inklearn::host::plot
