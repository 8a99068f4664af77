#pragma once
/// \file plot.hpp
/// Small figure module for result PNGs: one set of axes with ticks and labels, polylines, points,
/// translucent bands (a tube of covariance ellipses along a 2-D trajectory, or a 1-D band
/// between a lower and an upper curve) and a legend. Drawing uses OpenCV inside the .cpp only.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace inklearn::host::plot {

struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// A qualitative palette (colour-blind safe, Okabe-Ito): index modulo its size.
Color palette(int index);

enum class LineStyle { kSolid, kDashed };

class Figure {
 public:
  Figure(int width, int height);

  void set_title(std::string title) { title_ = std::move(title); }
  void set_labels(std::string x_label, std::string y_label);
  /// Equal scale on both axes (for 2-D shapes). Off by default.
  void set_equal_aspect(bool equal) { equal_aspect_ = equal; }

  /// A polyline through the rows of `xy` (N x 2). An empty label keeps it out of the legend.
  void add_line(const Eigen::MatrixXd& xy, Color color, double thickness, std::string label,
                LineStyle style = LineStyle::kSolid);
  /// A marker (filled circle) at `xy`.
  void add_point(const Eigen::Vector2d& xy, Color color, double radius, std::string label);
  /// The union of the n_sigma covariance ellipses centred on the rows of `centres` (N x 2),
  /// drawn with opacity `alpha` (0..1). `covariances` has one 2 x 2 matrix per row.
  void add_ellipse_band(const Eigen::MatrixXd& centres, const std::vector<Eigen::MatrixXd>& covariances,
                        double n_sigma, Color color, double alpha, std::string label);
  /// The area between lower(x) and upper(x) (1-D plots; each N x 2 rows (x, y)).
  void add_band(const Eigen::MatrixXd& lower, const Eigen::MatrixXd& upper, Color color, double alpha,
                std::string label);

  /// Renders and writes a PNG. \throws DataError when the file cannot be written.
  void save_png(const std::filesystem::path& file) const;

  /// What has been added, in drawing order (later elements are drawn on top).
  enum class Kind { kLine, kPoint, kEllipses, kBand };
  struct Element {
    Kind kind;
    Color color;
    double size = 1.0;     ///< line thickness or marker radius, pixels
    double alpha = 1.0;
    double n_sigma = 1.0;
    LineStyle style = LineStyle::kSolid;
    std::string label;
    Eigen::MatrixXd xy;    ///< line / centres / point / lower
    Eigen::MatrixXd upper; ///< band upper curve
    std::vector<Eigen::MatrixXd> covariances;
  };
  const std::vector<Element>& elements() const { return elements_; }

 private:
  int width_;
  int height_;
  std::string title_, x_label_, y_label_;
  bool equal_aspect_ = false;
  std::vector<Element> elements_;
};

/// "Nice" tick positions covering [lo, hi]: about `target` steps of 1, 2 or 5 times a power of ten.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace inklearn::host::plot
