// Tests of the "brush" renderer through the plugin boundary (PluginRegistry): shapes with known
// areas and widths, anti-aliasing, the empty canvas, and a 水-sized timing benchmark (hidden).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/renderer.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/deviation/deviation.hpp"
#include "inklearn/test/plugins.hpp"

using inklearn::GrayImage;
using inklearn::RenderRequest;
using inklearn::Trajectory;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::shared_ptr<inklearn::Renderer> make_brush(const nlohmann::json& params = nlohmann::json::object()) {
  inklearn::PluginRegistry registry;
  registry.load_file(inklearn::test::plugin_file("brush"));
  return registry.create_as<inklearn::Renderer>("brush", params);
}

// A straight trajectory from a to b with `steps` points and the same covariance everywhere.
Trajectory segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int steps, const Eigen::Matrix2d& cov) {
  Trajectory t;
  t.time.resize(steps);
  t.position.resize(steps, 2);
  for (int i = 0; i < steps; ++i) {
    const double w = steps == 1 ? 0.0 : static_cast<double>(i) / (steps - 1);
    t.time[i] = w;
    t.position.row(i) = (a + w * (b - a)).transpose();
    t.covariance.push_back(cov);
  }
  return t;
}

RenderRequest request(std::vector<Trajectory> strokes, int width = 200, int height = 120) {
  RenderRequest r;
  r.strokes = std::move(strokes);
  r.width = width;
  r.height = height;
  return r;
}

// Ink area in px: sum of (255 - gray) / 255.
double ink(const GrayImage& im) {
  double sum = 0.0;
  for (auto p : im.pixels) sum += (255.0 - p) / 255.0;
  return sum;
}

int gray_pixels(const GrayImage& im) {
  int n = 0;
  for (auto p : im.pixels) n += p > 0 && p < 255;
  return n;
}

}  // namespace

TEST_CASE("a circular covariance renders a disc of radius sqrt(scale * variance)") {
  const double radius = 20.0;
  for (int aa : {1, 4}) {
    for (double scale : {3.0, 9.0}) {
      const auto brush = make_brush({{"antialias", aa}, {"scale", scale}});
      const Eigen::Matrix2d cov = radius * radius / scale * Eigen::Matrix2d::Identity();
      const GrayImage im = brush->render(request({segment({100.3, 60.7}, {100.3, 60.7}, 1, cov)}));
      INFO("antialias " << aa << ", scale " << scale << ": ink " << ink(im) << " px^2");
      CHECK(ink(im) == Approx(kPi * radius * radius).epsilon(0.02));
      CHECK(im.at(100, 61) == 0);
      CHECK(im.at(100, 61 + 22) == 255);
      CHECK(im.at(100 + 22, 61) == 255);
    }
  }
}

TEST_CASE("a straight segment with constant covariance renders a capsule") {
  const double radius = 6.0, length = 120.0;
  const auto brush = make_brush({{"antialias", 4}});
  const Eigen::Matrix2d cov = radius * radius / 3.0 * Eigen::Matrix2d::Identity();
  // Only 4 trajectory points: the renderer densifies between them.
  const GrayImage im = brush->render(request({segment({40.0, 60.25}, {160.0, 60.25}, 4, cov)}));
  CHECK(ink(im) == Approx(2.0 * radius * length + kPi * radius * radius).epsilon(0.02));
  double across = 0.0;  // ink in column 100, i.e. the capsule's width there
  for (int row = 0; row < im.height; ++row) across += (255.0 - im.at(100, row)) / 255.0;
  CHECK(across == Approx(2.0 * radius).epsilon(0.02));
  CHECK(im.at(160 + 8, 60) == 255);
  CHECK(im.at(40 - 8, 60) == 255);
}

TEST_CASE("an anisotropic covariance renders an ellipse with the right axes") {
  // Major axis at 30 degrees, half-axes sqrt(3 * 300) = 30 and sqrt(3 * 12) = 6.
  const double angle = kPi / 6.0;
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  const Eigen::Matrix2d cov = r * Eigen::Vector2d(300.0, 12.0).asDiagonal() * r.transpose();
  const GrayImage im = make_brush()->render(request({segment({100.0, 60.0}, {100.0, 60.0}, 1, cov)}));
  CHECK(ink(im) == Approx(kPi * 30.0 * 6.0).epsilon(0.02));
  const Eigen::Vector2d along = Eigen::Vector2d(100.0, 60.0) + 27.0 * r.col(0),
                        across = Eigen::Vector2d(100.0, 60.0) + 9.0 * r.col(1);
  CHECK(im.at(static_cast<int>(std::lround(along[0])), static_cast<int>(std::lround(along[1]))) < 128);
  CHECK(im.at(static_cast<int>(std::lround(across[0])), static_cast<int>(std::lround(across[1]))) == 255);
}

TEST_CASE("anti-aliasing gives gray edges and the same ink as the binary render") {
  Eigen::Matrix2d cov;
  cov << 20.0, 5.0, 5.0, 8.0;
  const std::vector<Trajectory> strokes = {segment({30.2, 20.9}, {170.6, 95.1}, 30, cov),
                                           segment({20.0, 100.0}, {180.0, 30.0}, 2, 0.5 * cov)};
  const GrayImage binary = make_brush({{"antialias", 1}})->render(request(strokes));
  const GrayImage smooth = make_brush({{"antialias", 4}})->render(request(strokes));
  CHECK(gray_pixels(binary) == 0);
  CHECK(gray_pixels(smooth) > 300);
  CHECK(ink(smooth) == Approx(ink(binary)).epsilon(0.02));
  for (std::size_t i = 0; i < binary.pixels.size(); ++i)  // full-ink AA pixels are ink in the binary render
    if (smooth.pixels[i] == 0) CHECK(binary.pixels[i] == 0);
}

TEST_CASE("degenerate and off-canvas input renders without error") {
  const auto brush = make_brush();
  SECTION("no strokes: a white canvas") {
    const GrayImage im = brush->render(request({}, 37, 11));
    CHECK(im.width == 37);
    CHECK(im.height == 11);
    for (auto p : im.pixels) CHECK(p == 255);
  }
  SECTION("zero and slightly negative covariances draw (almost) nothing") {
    Eigen::Matrix2d negative;
    negative << -1e-9, 0.0, 0.0, 4.0;
    const GrayImage im = brush->render(request({segment({10.0, 10.0}, {50.0, 10.0}, 5, Eigen::Matrix2d::Zero()),
                                                segment({10.0, 40.0}, {50.0, 40.0}, 5, negative)}));
    CHECK(ink(im) < 45.0);  // at most a hairline
  }
  SECTION("strokes partly or wholly outside the canvas are clipped") {
    const Eigen::Matrix2d cov = 30.0 * Eigen::Matrix2d::Identity();
    const GrayImage im = brush->render(
        request({segment({-50.0, 60.0}, {100.0, 60.0}, 10, cov), segment({500.0, 500.0}, {600.0, 600.0}, 3, cov)}));
    CHECK(im.at(0, 60) == 0);
    CHECK(im.at(199, 60) == 255);
  }
}

TEST_CASE("deviation analysis + brush redraw a drawn band; the paper's width convention draws it 0.58 as wide") {
  // A band of half-width 5 around an oblique segment, as pixels; the trajectory is the segment with
  // a GMR-like covariance (1300 px^2 along, 30 px^2 across), time = arc length.
  const Eigen::Vector2d a(30.0, 50.3), b(170.0, 80.7);
  const double half_width = 5.0, length = (b - a).norm();
  const Eigen::Vector2d g = (b - a) / length, n(-g[1], g[0]);
  std::vector<Eigen::Vector2d> px;
  std::vector<double> t;
  GrayImage drawn{200, 120, std::vector<std::uint8_t>(200 * 120, 255)};
  for (int row = 0; row < 120; ++row)
    for (int col = 0; col < 200; ++col) {
      const Eigen::Vector2d x(col, row);
      const double s = std::clamp((x - a).dot(g), 0.0, length);
      if ((a + s * g - x).norm() > half_width) continue;
      px.push_back(x), t.push_back(s);
      drawn.pixels[static_cast<std::size_t>(row * 200 + col)] = 0;
    }
  Eigen::MatrixXd samples(static_cast<Eigen::Index>(px.size()), 2);
  for (std::size_t i = 0; i < px.size(); ++i) samples.row(static_cast<Eigen::Index>(i)) = px[i].transpose();
  const Trajectory tr =
      segment(a, b, static_cast<int>(length / 0.5) + 1, 1300.0 * g * g.transpose() + 30.0 * n * n.transpose());
  Trajectory timed = tr;
  timed.time *= length;
  auto iou = [&](const inklearn::DeviationOptions& o) {
    const auto da = inklearn::deviation_analysis(
        timed, samples, Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size())),
        Eigen::VectorXd(), o);
    const GrayImage im = make_brush({{"antialias", 1}})->render(request({da.trajectory}));
    int both = 0, either = 0;
    for (std::size_t i = 0; i < im.pixels.size(); ++i) {
      both += im.pixels[i] == 0 && drawn.pixels[i] == 0;
      either += im.pixels[i] == 0 || drawn.pixels[i] == 0;
    }
    return static_cast<double>(both) / either;
  };
  inklearn::DeviationOptions paper;
  paper.convention = inklearn::WidthConvention::kPaper;
  const double consistent_iou = iou({}), paper_iou = iou(paper);
  INFO("IoU with the drawn band: consistent " << consistent_iou << ", paper " << paper_iou);
  CHECK(consistent_iou > 0.9);
  CHECK(paper_iou == Approx(1.0 / std::sqrt(3.0)).epsilon(0.1));
}

TEST_CASE("the brush rejects a covariance count that does not match the steps, and jumps of 1e6 steps") {
  Trajectory t = segment({10.0, 10.0}, {20.0, 10.0}, 3, Eigen::Matrix2d::Identity());
  t.covariance.pop_back();
  CHECK_THROWS_AS(make_brush()->render(request({t})), inklearn::DataError);
  const Trajectory jump = segment({10.0, 10.0}, {1e9, 10.0}, 2, Eigen::Matrix2d::Identity());
  CHECK_THROWS_WITH(make_brush()->render(request({jump})), Catch::Matchers::Contains("not a pen trajectory"));
}

// Not run by default (`brush_tests "[.bench]" -s`): renders a 水-sized workload (4 strokes, 235 +
// 120 + 150 + 110 px long, brush half-width 6 to 9 px, 256 x 256) and prints the time per render.
TEST_CASE("benchmark: 水-sized rendering", "[.bench]") {
  const std::vector<Trajectory> strokes = {
      segment({128.0, 20.0}, {128.0, 235.0}, 430, 27.0 * Eigen::Matrix2d::Identity()),
      segment({40.0, 90.0}, {110.0, 140.0}, 240, 16.0 * Eigen::Matrix2d::Identity()),
      segment({220.0, 60.0}, {150.0, 150.0}, 300, 20.0 * Eigen::Matrix2d::Identity()),
      segment({150.0, 140.0}, {230.0, 220.0}, 220, 12.0 * Eigen::Matrix2d::Identity())};
  for (int aa : {1, 4}) {
    const auto brush = make_brush({{"antialias", aa}});
    const RenderRequest req = request(strokes, 256, 256);
    GrayImage im = brush->render(req);
    const int repeats = 200;
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    for (int i = 0; i < repeats; ++i) im = brush->render(req);
    const double cpu_ms = 1e3 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / repeats;
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / repeats;
    WARN("antialias " << aa << ": " << cpu_ms << " ms CPU (" << ms << " ms wall) per 256x256 render, ink " << ink(im)
                      << " px^2");
    CHECK(ink(im) > 5000.0);
  }
}
