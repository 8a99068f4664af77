#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/plot.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using namespace inklearn::host::plot;

TEST_CASE("nice ticks are round numbers covering the range") {
  const auto t = nice_ticks(-47.3, 52.1, 6);
  REQUIRE(t.size() == 5);
  CHECK(t.front() == -40.0);
  CHECK(t.back() == 40.0);
  CHECK(t[1] - t[0] == Approx(20.0));
  const auto small = nice_ticks(0.0, 1.0, 5);
  REQUIRE(small.size() == 6);
  CHECK(small[1] == Approx(0.2));
  CHECK(nice_ticks(3.0, 3.0, 4).size() >= 1);  // a degenerate range still gets a tick
}

TEST_CASE("a figure with every element kind writes a PNG of the requested size") {
  Figure fig(400, 300);
  fig.set_title("test");
  fig.set_labels("x", "y");
  fig.set_equal_aspect(true);
  Eigen::MatrixXd line(50, 2);
  for (int i = 0; i < 50; ++i) line.row(i) << i, std::sin(i / 8.0) * 10.0;
  const std::vector<Eigen::MatrixXd> covs(50, Eigen::Matrix2d::Identity());
  fig.add_ellipse_band(line, covs, 3.0, palette(0), 0.2, "3-sigma");
  fig.add_band(line, (line.array() + 2.0).matrix(), palette(1), 0.3, "band");
  fig.add_line(line, palette(2), 2.0, "line", LineStyle::kDashed);
  fig.add_point(Eigen::Vector2d(0, 0), palette(3), 4.0, "start");
  CHECK(fig.elements().size() == 4);
  const fs::path png = inklearn::test::scratch("plot_test.png");
  fig.save_png(png);
  std::ifstream in(png, std::ios::binary);
  unsigned char header[24] = {};
  in.read(reinterpret_cast<char*>(header), sizeof(header));
  CHECK(header[1] == 'P');
  CHECK(header[2] == 'N');
  CHECK(header[3] == 'G');
  // IHDR: big-endian width and height at bytes 16..23.
  CHECK(((header[16] << 24) | (header[17] << 16) | (header[18] << 8) | header[19]) == 400);
  CHECK(((header[20] << 24) | (header[21] << 16) | (header[22] << 8) | header[23]) == 300);
  CHECK_THROWS_AS(fig.add_ellipse_band(line, {}, 1.0, palette(0), 0.1, ""), inklearn::DataError);
  CHECK_THROWS_AS(fig.save_png("/nonexistent/dir/x.png"), inklearn::DataError);
}

TEST_CASE("scatter colours, arrows, an image frame and a grid of panels") {
  CHECK(sequential(0.0).r == 68);   // viridis ends
  CHECK(sequential(1.0).g == 231);
  CHECK(sequential(2.0).b == sequential(1.0).b);  // clamped
  Figure fig(300, 240);
  fig.set_y_down(true);
  Eigen::MatrixXd pts(3, 2);
  pts << 0, 0, 10, 5, 20, 10;
  fig.add_points(pts, {sequential(0.0), sequential(0.5), sequential(1.0)}, 2.0, "samples");
  fig.add_points(pts, {palette(1)}, 1.0, "");
  fig.add_arrow(Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 5), palette(2), 1.0, "direction");
  CHECK(fig.elements().size() == 3);
  CHECK(fig.elements()[0].colors.size() == 3);
  CHECK(fig.elements()[1].colors.empty());  // one colour for all points
  CHECK(fig.elements()[2].kind == Figure::Kind::kArrow);
  CHECK_THROWS_AS(fig.add_points(pts, {palette(0), palette(1)}, 1.0, ""), inklearn::DataError);
  CHECK_THROWS_AS(fig.add_points(pts, {}, 1.0, ""), inklearn::DataError);

  const fs::path png = inklearn::test::scratch("plot_grid_test.png");
  save_png_grid({fig, fig, fig}, 2, png);
  std::ifstream in(png, std::ios::binary);
  unsigned char header[24] = {};
  in.read(reinterpret_cast<char*>(header), sizeof(header));
  CHECK(((header[16] << 24) | (header[17] << 16) | (header[18] << 8) | header[19]) == 600);  // 2 columns
  CHECK(((header[20] << 24) | (header[21] << 16) | (header[22] << 8) | header[23]) == 480);  // 2 rows
  CHECK_THROWS_AS(save_png_grid({}, 2, png), inklearn::DataError);
  CHECK_THROWS_AS(save_png_grid({fig}, 0, png), inklearn::DataError);
}
