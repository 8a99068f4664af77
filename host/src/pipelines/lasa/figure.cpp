// figure.png of one LASA shape (see lasa.hpp).
#include "inklearn/host/plot.hpp"
#include "pipelines/lasa/lasa.hpp"

namespace inklearn::host::lasa {

void draw_shape_figure(const LasaShape& shape, const ShapeResult& r, const Options& options,
                       const std::filesystem::path& file) {
  using plot::Color;
  plot::Figure fig(options.figure_width, options.figure_height);
  fig.set_title("LASA " + shape.name + ": " + std::to_string(shape.demos.size()) + " demos, " +
                std::to_string(r.fit.mixture.size()) + "-component mixture");
  fig.set_labels("x", "y");
  fig.set_equal_aspect(true);
  const Color band{0, 114, 178};
  fig.add_ellipse_band(r.gmr.position, r.gmr.covariance, 3.0, band, 0.15, "GMR 3-sigma");
  fig.add_ellipse_band(r.gmr.position, r.gmr.covariance, 1.0, band, 0.30, "GMR 1-sigma");
  for (std::size_t i = 0; i < shape.demos.size(); ++i)
    fig.add_line(shape.demos[i].position, Color{150, 150, 150}, 1.0, i == 0 ? "demonstrations" : "");
  fig.add_line(r.gmr.position, band, 2.5, "GMR mean");
  fig.add_line(r.reproduction.position, Color{213, 94, 0}, 2.0, "DMP reproduction", plot::LineStyle::kDashed);
  fig.add_line(r.generalised.position, Color{0, 158, 115}, 2.0, "DMP from a new start");
  fig.add_point(r.gmr.position.row(0).transpose(), Color{213, 94, 0}, 4.0, "start");
  fig.add_point(r.generalised.position.row(0).transpose(), Color{0, 158, 115}, 4.0, "new start");
  fig.add_point(r.gmr.position.row(r.gmr.steps() - 1).transpose(), Color{0, 0, 0}, 4.0, "goal");
  fig.save_png(file);
}

}  // namespace inklearn::host::lasa
