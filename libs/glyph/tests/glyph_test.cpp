// Tests of the glyph module: SVG path and document parsing (with their errors), the em-to-image
// transform, Bézier flattening, geometry tests and the anti-aliased rasteriser. The comparison of
// the renderer with the reference PNGs is in plugins/hanzi-strokes/tests (it needs a PNG reader).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "inklearn/core/errors.hpp"
#include "inklearn/glyph/glyph.hpp"

namespace g = inklearn::glyph;
using Catch::Matchers::Contains;
using inklearn::DataError;

namespace {

const std::string kDataDir = std::string(INKLEARN_SOURCE_DIR) + "/tests/data/hanzi/";

// A closed square path in em units whose image (256 x 256) is [u0, u1] x [v0, v1].
std::string square_path(double u0, double v0, double u1, double v1) {
  auto x = [](double u) { return std::to_string(4 * u); };
  auto y = [](double v) { return std::to_string(g::kEmTop - 4 * v); };
  return "M " + x(u0) + " " + y(v0) + " L " + x(u1) + " " + y(v0) + " L " + x(u1) + " " + y(v1) + " L " + x(u0) + " " +
         y(v1) + " Z";
}

g::Outline square_outline(double u0, double v0, double u1, double v1) {
  return g::flatten(g::parse_svg_path(square_path(u0, v0, u1, v1)), g::EmTransform::for_image(256, 256));
}

}  // namespace

TEST_CASE("SVG paths: absolute M/L/Q/C/Z parse; repeated pairs continue the command") {
  const g::Path p = g::parse_svg_path("M 1 2 L 3 4 5 6 Q 7 8 9 10 C 1,1 2,2 3,3 Z");
  REQUIRE(p.size() == 6);
  CHECK(p[0].op == g::PathCommand::Op::kMove);
  CHECK(p[1].op == g::PathCommand::Op::kLine);
  CHECK(p[2].op == g::PathCommand::Op::kLine);
  CHECK(p[2].points[0] == Eigen::Vector2d(5, 6));
  CHECK(p[3].op == g::PathCommand::Op::kQuad);
  CHECK(p[3].points[1] == Eigen::Vector2d(9, 10));
  CHECK(p[4].op == g::PathCommand::Op::kCubic);
  CHECK(p[4].points[2] == Eigen::Vector2d(3, 3));
  CHECK(p[5].op == g::PathCommand::Op::kClose);
  CHECK(g::parse_svg_path("M 0 0 1 1 2 2").size() == 3);  // pairs after M are line-to's
}

TEST_CASE("SVG paths: unsupported commands and missing numbers are DataErrors naming the place") {
  CHECK_THROWS_WITH(g::parse_svg_path("M 0 0 l 5 5", "s1"), Contains("s1") && Contains("unsupported path command 'l'"));
  CHECK_THROWS_WITH(g::parse_svg_path("M 0 0 H 5"), Contains("unsupported path command 'H'"));
  CHECK_THROWS_WITH(g::parse_svg_path("M 0 0 L 5"), Contains("expected a finite number for 'L'"));
  CHECK_THROWS_WITH(g::parse_svg_path("L 0 0"), Contains("must start with 'M'"));
  CHECK_THROWS_WITH(g::parse_svg_path("M 0 0 L 1 1 Z 4"), Contains("a number without a command letter"));
  CHECK_THROWS_WITH(g::parse_svg_path("   "), Contains("the path is empty"));
  CHECK_THROWS_AS(g::parse_svg_path("M 0 x"), DataError);
}

TEST_CASE("documents: 水 parses to 4 strokes with medians; malformed documents are DataErrors") {
  const g::Glyph water = g::load_glyph(kDataDir + "6c34.json");
  REQUIRE(water.strokes.size() == 4);
  REQUIRE(water.medians.size() == 4);
  CHECK(water.medians[0].rows() == 10);
  CHECK(water.medians[0](0, 0) == 473);
  CHECK(water.medians[0](0, 1) == 814);
  CHECK(water.medians[3].rows() == 7);

  const nlohmann::json stroke = square_path(10, 10, 20, 20);
  const nlohmann::json median = {{40, 800}, {80, 800}};
  CHECK_THROWS_WITH(g::parse_glyph({{"medians", {median}}}, "doc"),
                    Contains("doc") && Contains("\"strokes\" is missing"));
  CHECK_THROWS_WITH(g::parse_glyph({{"strokes", {stroke}}}), Contains("\"medians\" is missing"));
  CHECK_THROWS_WITH(g::parse_glyph({{"strokes", {stroke, stroke}}, {"medians", {median}}}),
                    Contains("2 strokes but 1 medians"));
  CHECK_THROWS_WITH(g::parse_glyph({{"strokes", nlohmann::json::array()}, {"medians", nlohmann::json::array()}}),
                    Contains("no strokes"));
  CHECK_THROWS_WITH(g::parse_glyph({{"strokes", {stroke}}, {"medians", {{{1, 2}}}}}), Contains("at least 2"));
  CHECK_THROWS_WITH(g::parse_glyph({{"strokes", {stroke}}, {"medians", {{{1, 2}, {3}}}}}), Contains("point 1"));
  CHECK_THROWS_WITH(g::parse_glyph({{"strokes", {5}}, {"medians", {median}}}), Contains("SVG path string"));
  CHECK_THROWS_WITH(g::parse_glyph({{"strokes", {"M 0 0 A 1 1"}}, {"medians", {median}}}), Contains("stroke 1"));
  CHECK_THROWS_WITH(g::parse_glyph({{"strokes", {stroke}}, {"medians", {median}}, {"radStrokes", {3}}}),
                    Contains("radStrokes"));
  CHECK_THROWS_WITH(g::parse_glyph(nlohmann::json::array()), Contains("JSON object"));
  CHECK_THROWS_WITH(g::load_glyph(kDataDir + "no-such.json"), Contains("cannot open"));
}

TEST_CASE("the em box maps onto the image: (0, 900) to the top left, (1024, -124) to the bottom right") {
  const g::EmTransform t = g::EmTransform::for_image(256, 256);
  CHECK((t({0, 900}) - Eigen::Vector2d(0, 0)).norm() < 1e-12);
  CHECK((t({1024, -124}) - Eigen::Vector2d(256, 256)).norm() < 1e-12);
  CHECK((t({512, 388}) - Eigen::Vector2d(128, 128)).norm() < 1e-12);
  const g::EmTransform wide = g::EmTransform::for_image(512, 128);
  CHECK((wide({1024, -124}) - Eigen::Vector2d(512, 128)).norm() < 1e-12);
  const Eigen::MatrixXd s = g::to_sample_frame(Eigen::MatrixXd::Constant(1, 2, 3.5));
  CHECK(s(0, 0) == 3.0);
  CHECK(s(0, 1) == 3.0);
}

TEST_CASE("flattening keeps quadratic and cubic Béziers within the tolerance") {
  const double tol = 0.05;
  const g::Outline o = g::flatten(g::parse_svg_path("M 0 900 Q 400 100 800 900 C 700 1400 100 1400 0 900 Z"),
                                  g::EmTransform::for_image(256, 256), tol);
  REQUIRE(o.contours.size() == 1);
  const Eigen::MatrixXd poly = o.contours[0];
  CHECK(poly.rows() > 20);
  Eigen::MatrixXd closed(poly.rows() + 1, 2);
  closed << poly, poly.row(0);
  const g::EmTransform t = g::EmTransform::for_image(256, 256);
  double worst = 0;
  for (int i = 0; i <= 1000; ++i) {
    const double s = i / 1000.0, r = 1 - s;
    const Eigen::Vector2d q =
        r * r * Eigen::Vector2d(0, 900) + 2 * r * s * Eigen::Vector2d(400, 100) + s * s * Eigen::Vector2d(800, 900);
    const Eigen::Vector2d c = r * r * r * Eigen::Vector2d(800, 900) + 3 * r * r * s * Eigen::Vector2d(700, 1400) +
                              3 * r * s * s * Eigen::Vector2d(100, 1400) + s * s * s * Eigen::Vector2d(0, 900);
    worst = std::max({worst, g::distance_to_polyline(closed, t(q)), g::distance_to_polyline(closed, t(c))});
  }
  CHECK(worst <= tol + 1e-9);
  CHECK(o.bounds.min().x() == Approx(0).margin(1e-12));
  CHECK(o.bounds.max().x() == Approx(200).margin(1e-12));
}

TEST_CASE("geometry: winding, containment and distances") {
  const g::Outline sq = square_outline(10, 10, 20, 20);
  CHECK(g::contains(sq, {15, 15}));
  CHECK_FALSE(g::contains(sq, {25, 15}));
  CHECK(std::abs(g::winding_number(sq, {15, 15})) == 1);
  CHECK(g::winding_number(sq, {5, 15}) == 0);
  CHECK(g::distance_to_outline(sq, {15, 15}) == Approx(5));
  CHECK(g::distance_to_outline(sq, {23, 24}) == Approx(5));
  Eigen::MatrixXd line(2, 2);
  line << 0, 0, 10, 0;
  CHECK(g::distance_to_polyline(line, {5, 3}) == Approx(3));
  CHECK(g::distance_to_polyline(line, {-3, 4}) == Approx(5));
  CHECK(g::distance_to_polyline(line.topRows(1), {3, 4}) == Approx(5));
  CHECK_THROWS_AS(g::distance_to_polyline(Eigen::MatrixXd(0, 2), {0, 0}), DataError);
}

TEST_CASE("rasteriser: exact area coverage of a square on pixel fractions") {
  const g::Outline sq = square_outline(1.25, 1.25, 3.75, 3.75);
  const std::vector<float> c = g::coverage(sq, 6, 6);
  auto at = [&](int col, int row) { return c[static_cast<std::size_t>(row * 6 + col)]; };
  CHECK(at(2, 2) == Approx(1.0));
  CHECK(at(1, 1) == Approx(0.5625));
  CHECK(at(2, 1) == Approx(0.75));
  CHECK(at(3, 3) == Approx(0.5625));
  CHECK(at(0, 0) == 0.0f);
  double total = 0;
  for (float v : c) total += v;
  CHECK(total == Approx(6.25));
  CHECK_THROWS_AS(g::coverage(sq, 6, 6, {0, g::FillRule::kNonZero}), DataError);
  CHECK_THROWS_AS(g::coverage(sq, 0, 6), DataError);
}

TEST_CASE("rasteriser: fill rules differ on overlapping contours; clipping at the border") {
  // Two same-direction squares overlapping in [4, 6] x [0, 10]: non-zero fills the overlap.
  const std::string d = square_path(0, 0, 6, 10) + " " + square_path(4, 0, 10, 10);
  const g::Outline o = g::flatten(g::parse_svg_path(d), g::EmTransform::for_image(256, 256));
  REQUIRE(o.contours.size() == 2);
  const auto nonzero = g::coverage(o, 12, 12, {16, g::FillRule::kNonZero});
  const auto evenodd = g::coverage(o, 12, 12, {16, g::FillRule::kEvenOdd});
  CHECK(nonzero[5 * 12 + 5] == Approx(1.0));
  CHECK(evenodd[5 * 12 + 5] == 0.0f);
  CHECK(evenodd[5 * 12 + 2] == Approx(1.0));
  CHECK_FALSE(g::contains(o, {5, 5}, g::FillRule::kEvenOdd));
  CHECK(g::contains(o, {5, 5}, g::FillRule::kNonZero));
  // A shape reaching past the image edge is clipped, not wrapped.
  const auto clipped = g::coverage(square_outline(-2, -2, 2.5, 2.5), 4, 4);
  CHECK(clipped[0] == Approx(1.0));
  CHECK(clipped[2] == Approx(0.5));
  CHECK(clipped[3] == 0.0f);
}

TEST_CASE("水: inside_mask agrees with contains() at every pixel centre; the medians lie on ink") {
  const g::PixelGlyph px = g::to_pixels(g::load_glyph(kDataDir + "6c34.json"), 256, 256);
  for (const g::Outline& o : px.outlines) {
    const auto mask = g::inside_mask(o, 256, 256);
    std::size_t disagree = 0, inside = 0;
    for (int r = 0; r < 256; ++r)
      for (int c = 0; c < 256; ++c) {
        const bool m = mask[static_cast<std::size_t>(r * 256 + c)] != 0;
        inside += m;
        disagree += m != g::contains(o, {c + 0.5, r + 0.5});
      }
    CHECK(disagree == 0);
    CHECK(inside > 500);
  }
  const inklearn::GrayImage image = g::rasterise(px);
  REQUIRE(image.width == 256);
  REQUIRE(image.pixels.size() == 256u * 256u);
  int on_ink = 0, total = 0;
  for (const Eigen::MatrixXd& m : px.medians)
    for (Eigen::Index i = 0; i + 1 < m.rows(); ++i)
      for (int k = 0; k < 20; ++k) {
        const Eigen::RowVector2d p = m.row(i) + (m.row(i + 1) - m.row(i)) * (k / 20.0);
        on_ink += image.at(static_cast<int>(p.x()), static_cast<int>(p.y())) < 128;
        ++total;
      }
  CHECK(on_ink >= 0.99 * total);
  CHECK(g::ink_iou(image, image) == 1.0);
  CHECK_THROWS_AS(g::ink_iou(image, inklearn::GrayImage{2, 2, std::vector<std::uint8_t>(4, 255)}), DataError);
  CHECK_THROWS_AS(g::to_pixels(g::load_glyph(kDataDir + "6c34.json"), 0, 256), DataError);
}
