#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/plot.hpp"
#include "inklearn/host/plot_mixture.hpp"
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
  CHECK(nice_ticks(3.0, 3.0, 4).size() >= 1);       // a degenerate range still gets a tick
  const auto whole = nice_ticks(0.8, 2.2, 6, 1.0);  // iterations: no 1.2, 1.4, ...
  REQUIRE(whole.size() == 2);
  CHECK(whole[0] == 1.0);
  CHECK(whole[1] == 2.0);
}

TEST_CASE("tick labels carry the decimals their step needs") {
  CHECK(tick_label(50.0, 10.0) == "50");
  CHECK(tick_label(0.4, 0.2) == "0.4");
  CHECK(tick_label(-2.93969, 0.0001) == "-2.9397");
  CHECK(tick_label(-2.9398, 0.0001) != tick_label(-2.9397, 0.0001));  // neighbours differ
  CHECK(tick_label(-0.0, 1.0) == "0");
  CHECK(tick_label(2.5e7, 5e6) == "2.5e+07");
  CHECK(tick_label(3e-5, 1e-5) == "3e-05");
  CHECK(tick_label(1.0, 0.0) == "1");  // a single tick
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
  CHECK(sequential(0.0).r == 68);  // viridis ends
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

namespace {
// A component in the frame y = Q (x - T) rotated by `angle`.
inklearn::Component frame_component(inklearn::AxisType type, double angle, double c, double b) {
  inklearn::Component k;
  k.type = type;
  k.weight = 1.0;
  k.translation = Eigen::Vector2d(10.0, -4.0);
  k.rotation << std::cos(angle), std::sin(angle), -std::sin(angle), std::cos(angle);
  k.curvature = c;
  k.offset = b;
  k.sigma1 = 25.0;
  k.sigma2 = 4.0;
  k.mean = k.translation;
  k.covariance = Eigen::Matrix2d::Identity();
  return k;
}
}  // namespace

TEST_CASE("component axis: a straight axis is the major line, a curved one the parabola, normals across") {
  using inklearn::AxisType;
  const auto line = frame_component(AxisType::kLinear, 0.3, 0.0, 0.0);
  const AxisBand s = component_axis(line, -5.0, 7.0, 13);
  REQUIRE(s.axis.rows() == 13);
  const Eigen::Vector2d major = line.rotation.row(0).transpose();
  CHECK((s.axis.row(0).transpose() - (line.translation - 5.0 * major)).norm() < 1e-12);
  CHECK((s.axis.row(12).transpose() - (line.translation + 7.0 * major)).norm() < 1e-12);
  for (Eigen::Index i = 0; i < 13; ++i) {
    CHECK(s.normal.row(i).norm() == Approx(1.0));
    CHECK(std::abs(s.normal.row(i).dot(major.transpose())) < 1e-12);
  }

  const auto curved = frame_component(AxisType::kCurved, -0.7, 0.05, 1.5);
  const AxisBand p = component_axis(curved, -8.0, 12.0, 200);
  double arc = 0.0;
  for (Eigen::Index i = 0; i < p.axis.rows(); ++i) {
    const Eigen::Vector2d y = curved.rotation * (p.axis.row(i).transpose() - curved.translation);
    CHECK(y.y() == Approx(0.05 * y.x() * y.x() + 1.5).margin(1e-9));  // on the parabola
    if (i > 0) {
      const Eigen::Vector2d tangent = (p.axis.row(i) - p.axis.row(i - 1)).transpose();
      arc += tangent.norm();
      CHECK(std::abs(tangent.normalized().dot(p.normal.row(i).transpose())) < 0.05);  // across the axis
    }
  }
  CHECK(arc == Approx(20.0).epsilon(1e-3));  // the L1 range is arc length

  const Eigen::MatrixXd o = p.outline(3.0);
  REQUIRE(o.rows() == 2 * 200 + 1);
  CHECK((o.row(0) - o.row(400)).norm() == 0.0);          // closed
  CHECK((o.row(0) - o.row(399)).norm() == Approx(6.0));  // both sides of the first point
  CHECK((o.row(199).transpose() - (p.axis.row(199) - 3.0 * p.normal.row(199)).transpose()).norm() < 1e-12);
}

TEST_CASE("mixture figure: 1- and 3-sigma bands, samples and axes; a 3-D mixture is refused") {
  using inklearn::AxisType;
  const auto a = frame_component(AxisType::kCurved, 0.2, 0.04, 0.0);
  auto b = frame_component(AxisType::kLinear, 1.2, 0.0, 0.0);
  b.weight = 0.5;
  const inklearn::Mixture m(2, {a, b});
  Eigen::MatrixXd x(6, 2);
  x << 0, 0, 10, -4, 12, -3, 20, 5, 21, 6, 22, 7;
  inklearn::AxisCoordinates axes;
  axes.component = (Eigen::VectorXi(6) << 0, 0, 0, 1, 1, 1).finished();
  axes.l1 = (Eigen::VectorXd(6) << -3, 0, 4, -1, 0, 2).finished();
  axes.l2 = Eigen::VectorXd::Zero(6);
  Figure fig(400, 300);
  add_mixture(fig, m, x, axes, 2, 2.0);
  // per component: the 3-sigma band; the samples; per component the 1-sigma outline and the axis
  REQUIRE(fig.elements().size() == 2 + 1 + 2 * 2);
  const auto& e = fig.elements();
  CHECK(e[0].kind == Figure::Kind::kBand);
  CHECK(e[0].color.r == palette(2).r);
  CHECK((e[0].upper.row(0) - e[0].xy.row(0)).norm() == Approx(2.0 * 3.0 * 2.0));  // 2 x 3 sigma, sigma = sqrt(4)
  CHECK(e[2].kind == Figure::Kind::kPoint);
  CHECK(e[2].colors.size() == 6);
  CHECK(e[2].colors[5].g == palette(3).g);
  CHECK(e[3].kind == Figure::Kind::kLine);
  CHECK((e[3].xy.row(0) - e[3].xy.row(e[3].xy.rows() - 2)).norm() == Approx(2.0 * 2.0));  // 1-sigma outline
  CHECK(e[4].style == LineStyle::kSolid);                                                 // curved axis
  CHECK(e[6].style == LineStyle::kDashed);                                                // straight axis
  add_mixture_legend(fig);
  CHECK(fig.elements().size() == 7 + 4);
  fig.save_png(inklearn::test::scratch("plot_mixture_test.png"));

  axes.component.setZero();  // component 1 has no sample: no band, no axis
  Figure one(400, 300);
  add_mixture(one, m, x, axes, 0, 2.0);
  CHECK(one.elements().size() == 1 + 1 + 2);

  Eigen::MatrixXd x3 = Eigen::MatrixXd::Zero(6, 3);
  const inklearn::Mixture m3(
      3, {inklearn::Mixture::linear_component(1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity())});
  CHECK_THROWS_AS(add_mixture(one, m3, x3, axes, 0, 2.0), inklearn::DataError);
  axes.l1.resize(3);
  CHECK_THROWS_AS(add_mixture(one, m, x, axes, 0, 2.0), inklearn::DataError);
}

TEST_CASE("EM trace: mean per sample, the fuzzy->EM switch and the Ceres refinement from the details") {
  inklearn::FitResult fit;
  fit.log_likelihood_trace = {-500.0, -300.0, -250.0, -240.0, -239.0};
  fit.details = {{"fuzzy_iterations", 2}};
  Trace t = fit_trace(fit, 100, "fgmm");
  REQUIRE(t.mean_log_likelihood.size() == 5);
  CHECK(t.mean_log_likelihood[1] == Approx(-3.0));
  REQUIRE(t.fuzzy_switch);
  CHECK(*t.fuzzy_switch == 2);
  CHECK_FALSE(t.refined);
  Figure fig = trace_figure({t}, 400, 300);
  // fuzzy part (dashed, trace indices 0..2), EM part (solid, 2..4), the switch marker, the legend
  REQUIRE(fig.elements().size() >= 3);
  CHECK(fig.elements()[0].style == LineStyle::kDashed);
  CHECK(fig.elements()[0].xy.rows() == 3);
  CHECK(fig.elements()[0].xy(0, 0) == 1.0);  // iteration 1 = the trace's first entry
  CHECK(fig.elements()[1].xy.rows() == 3);
  CHECK(fig.elements()[1].label == "fgmm");
  CHECK(fig.elements()[2].xy(0, 0) == 3.0);
  fig.save_png(inklearn::test::scratch("plot_trace_test.png"));

  fit.details = {{"fuzzy_iterations", 0}};  // acagmm: no fuzzy phase
  CHECK_FALSE(fit_trace(fit, 100, "").fuzzy_switch);
  fit.details = {{"fuzzy_iterations", 4}};  // schedule "only": no EM after it
  CHECK_FALSE(fit_trace(fit, 100, "").fuzzy_switch);
  fit.details = {{"fuzzy_iterations", 1}, {"refined_components", 2}, {"log_likelihood", -230.0}};  // fgmm-ceres
  t = fit_trace(fit, 100, "");
  REQUIRE(t.refined);
  CHECK(*t.refined == Approx(-2.3));
  fit.details = {{"k", 2}, {"log_likelihood", -239.0}};  // gmm: neither
  t = fit_trace(fit, 100, "");
  CHECK_FALSE(t.fuzzy_switch);
  CHECK_FALSE(t.refined);
  CHECK(trace_figure({t}, 400, 300).elements().size() == 1);
}
