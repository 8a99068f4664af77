// Tests of the "skeleton" plugin through the real plugin boundary (PluginRegistry): simple
// characters of the committed test data, the plain UKai image of 水, and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/stroke_extractor.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/test/plugins.hpp"

using Catch::Matchers::Contains;
using inklearn::GrayImage;
using inklearn::StrokeSet;

namespace {

GrayImage load_png(const std::string& name) {
  const cv::Mat m = cv::imread(std::string(INKLEARN_SOURCE_DIR) + "/tests/data/hanzi/" + name, cv::IMREAD_GRAYSCALE);
  REQUIRE(!m.empty());
  return GrayImage{m.cols, m.rows, std::vector<std::uint8_t>(m.datastart, m.dataend)};
}

StrokeSet extract(const GrayImage& image, const nlohmann::json& params = nlohmann::json::object(),
                  const nlohmann::json& prior = nullptr) {
  inklearn::PluginRegistry registry;
  registry.load_file(inklearn::test::plugin_file("skeleton"));
  const auto x = registry.create_as<inklearn::StrokeExtractor>("skeleton", params);
  return x->extract({image, prior, "test image"}, inklearn::RunContext{});
}

nlohmann::json load_doc(const std::string& name) {
  std::ifstream in(std::string(INKLEARN_SOURCE_DIR) + "/tests/data/hanzi/" + name);
  REQUIRE(in.good());
  return nlohmann::json::parse(in);
}

// The document's median k in the sample frame of a 256 x 256 image (em box -> pixels - 0.5).
Eigen::RowVector2d prior_point(const nlohmann::json& doc, std::size_t k, bool end) {
  const nlohmann::json& m = doc["medians"][k];
  const nlohmann::json& p = end ? m.back() : m.front();
  return {p[0].get<double>() * 0.25 - 0.5, (900.0 - p[1].get<double>()) * 0.25 - 0.5};
}

GrayImage blank(int w, int h, std::uint8_t value = 255) {
  return GrayImage{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w * h), value)};
}

std::size_t ink_pixels(const GrayImage& im, int threshold) {
  std::size_t n = 0;
  for (auto p : im.pixels) n += p < threshold;
  return n;
}

std::size_t samples(const StrokeSet& s) {
  std::size_t n = 0;
  for (const auto& st : s.strokes) n += static_cast<std::size_t>(st.samples.rows());
  return n;
}

// Displacement from the first to the last point of a median.
Eigen::RowVector2d travel(const Eigen::MatrixXd& m) { return m.row(m.rows() - 1) - m.row(0); }

}  // namespace

TEST_CASE("一 gives one horizontal stroke written left to right, holding all the ink") {
  const GrayImage one = load_png("4e00.png");
  for (const char* thinning : {"zhang-suen", "guo-hall"}) {
    INFO(thinning);
    const StrokeSet s = extract(one, {{"thinning", thinning}, {"threshold", 128}});
    REQUIRE(s.strokes.size() == 1);
    const Eigen::RowVector2d d = travel(s.strokes[0].median);
    CHECK(d.x() > 150);                    // spans most of the 256 px width, left to right
    CHECK(std::abs(d.y()) < 0.2 * d.x());  // horizontal
    CHECK(samples(s) == ink_pixels(one, 128));
  }
}

TEST_CASE("十 gives a horizontal stroke (left to right), then the vertical one (top to bottom)") {
  const StrokeSet s = extract(load_png("5341.png"));
  REQUIRE(s.strokes.size() == 2);
  // 横 before 竖 where they cross (order "crossings"); by the tops of their boxes alone the vertical
  // would come first.
  CHECK(std::abs(travel(s.strokes[0].median).x()) > std::abs(travel(s.strokes[0].median).y()));
  const StrokeSet by_box = extract(load_png("5341.png"), {{"order", "bbox"}});
  CHECK(std::abs(travel(by_box.strokes[0].median).y()) > std::abs(travel(by_box.strokes[0].median).x()));
  int horizontal = 0, vertical = 0;
  for (const auto& st : s.strokes) {
    const Eigen::RowVector2d d = travel(st.median);
    if (d.x() > 100 && std::abs(d.y()) < 0.3 * d.x()) ++horizontal;
    if (d.y() > 100 && std::abs(d.x()) < 0.3 * d.y()) ++vertical;
  }
  CHECK(horizontal == 1);
  CHECK(vertical == 1);
}

TEST_CASE("the plain UKai image of 水 (no stroke data) gives directed strokes covering the ink") {
  const GrayImage water = load_png("ukai_6c34.png");
  const StrokeSet s = extract(water, {{"threshold", 128}, {"direction", "dominant"}});
  CHECK(s.strokes.size() == 4);  // like the font's 水: vertical hook, 横撇, short 撇, 捺
  CHECK(samples(s) == ink_pixels(water, 128));
  for (const auto& st : s.strokes) {
    CHECK(st.median.allFinite());
    const Eigen::RowVector2d d = travel(st.median);
    CHECK((std::abs(d.x()) >= std::abs(d.y()) ? d.x() >= 0 : d.y() >= 0));  // method.md §1 directions
  }
  // The first stroke is the central vertical hook, written downwards from the top.
  const Eigen::MatrixXd& first = s.strokes[0].median;
  CHECK(travel(first).y() > 120);
  CHECK(first(0, 1) < 40);
  // Writing order: the tops of the strokes' boxes do not go up by more than the row tolerance.
  for (std::size_t k = 1; k < s.strokes.size(); ++k)
    CHECK(s.strokes[k].median.col(1).minCoeff() >= s.strokes[k - 1].median.col(1).minCoeff() - 8 - 2);
}

TEST_CASE("with the prior, the UKai 水 comes out in the prior's order and direction") {
  const GrayImage water = load_png("ukai_6c34.png");
  const nlohmann::json doc = load_doc("6c34.json");
  const StrokeSet plain = extract(water, {{"threshold", 128}});
  const StrokeSet s = extract(water, {{"threshold", 128}}, doc);
  REQUIRE(s.strokes.size() == 4);
  CHECK(samples(s) == ink_pixels(water, 128));
  // Stroke k starts nearer the prior's start k than its end k, and nearer start k than any other
  // start: the UKai glyph is not the prior's, so the bound is loose (25 px of 256).
  for (std::size_t k = 0; k < 4; ++k) {
    INFO("stroke " << k + 1);
    const Eigen::MatrixXd& m = s.strokes[k].median;
    const Eigen::RowVector2d a = m.row(0), b = m.row(m.rows() - 1);
    CHECK((a - prior_point(doc, k, false)).norm() < 25);
    CHECK((b - prior_point(doc, k, true)).norm() < 25);
    CHECK((a - prior_point(doc, k, false)).norm() < (a - prior_point(doc, k, true)).norm());
  }
  // Without it the rules swap the 横撇 and the short 撇 (docs/stroke-extraction.md).
  REQUIRE(plain.strokes.size() == 4);
  CHECK((plain.strokes[1].median.row(0) - s.strokes[2].median.row(0)).norm() < 3);
  // "ignore" keeps the rules.
  CHECK(extract(water, {{"threshold", 128}, {"prior", "ignore"}}, doc).strokes[1].median == plain.strokes[1].median);
}

TEST_CASE("a prior written the other way turns the stroke around") {
  const GrayImage one = load_png("4e00.png");
  nlohmann::json doc = load_doc("4e00.json");
  const StrokeSet forward = extract(one, {{"threshold", 128}}, doc);
  REQUIRE(forward.strokes.size() == 1);
  CHECK(travel(forward.strokes[0].median).x() > 150);
  std::reverse(doc["medians"][0].begin(), doc["medians"][0].end());
  const StrokeSet backward = extract(one, {{"threshold", 128}}, doc);
  REQUIRE(backward.strokes.size() == 1);
  CHECK(travel(backward.strokes[0].median).x() < -150);  // right to left, as the (reversed) prior
  CHECK_THROWS_AS(extract(one, {}, nlohmann::json{{"medians", 1}}), inklearn::DataError);
}

TEST_CASE("a flat stroke rising to the right starts at its thick end (提 up-right, flat 撇 down-left)") {
  // A tapered band from (40, 150) to (210, 80): 18 px wide at one end, 4 px at the other.
  auto tapered = [](bool thick_at_left) {
    cv::Mat m(200, 250, CV_8UC1, cv::Scalar(255));
    const cv::Point2d a(40, 150), b(210, 80), n = cv::Point2d(70, 170) * (1.0 / std::hypot(70.0, 170.0));
    const double ha = thick_at_left ? 9 : 2, hb = thick_at_left ? 2 : 9;
    const std::vector<cv::Point> poly{a + n * ha, b + n * hb, b - n * hb, a - n * ha};
    cv::fillConvexPoly(m, poly, cv::Scalar(0), cv::LINE_AA);
    return GrayImage{m.cols, m.rows, std::vector<std::uint8_t>(m.datastart, m.dataend)};
  };
  const StrokeSet ti = extract(tapered(true));
  REQUIRE(ti.strokes.size() == 1);
  CHECK(travel(ti.strokes[0].median).x() > 100);  // from the thick lower-left end up to the right
  const StrokeSet pie = extract(tapered(false));
  REQUIRE(pie.strokes.size() == 1);
  CHECK(travel(pie.strokes[0].median).x() < -100);  // from the thick upper-right end down to the left
  // The plain rule of method.md §1 writes both left to right.
  CHECK(travel(extract(tapered(false), {{"direction", "dominant"}}).strokes[0].median).x() > 100);
}

TEST_CASE("bad input: blank page, uniform gray, 1x1, a one-pixel stroke, all ink") {
  CHECK_THROWS_WITH(extract(blank(64, 64)), Contains("no ink"));
  CHECK_THROWS_WITH(extract(blank(64, 64, 128)), Contains("no ink"));  // one gray level, Otsu has no split
  CHECK_THROWS_WITH(extract(blank(1, 1)), Contains("no ink"));
  CHECK_THROWS_WITH(extract(GrayImage{}), Contains("empty"));

  // A single ink pixel is a one-sample stroke with a zero-length median at that pixel.
  GrayImage dot = blank(32, 32);
  dot.pixels[10 * 32 + 7] = 0;
  const StrokeSet d = extract(dot);
  REQUIRE(d.strokes.size() == 1);
  REQUIRE(d.strokes[0].samples.rows() == 1);
  CHECK(d.strokes[0].samples(0, 0) == 7);
  CHECK(d.strokes[0].samples(0, 1) == 10);
  CHECK(d.strokes[0].median.rows() == 2);
  CHECK(d.strokes[0].median(0, 0) == 7);
  CHECK(extract(blank(1, 1, 0), {{"threshold", 128}}).strokes.size() == 1);

  // All ink: some strokes, every pixel assigned, nothing non-finite.
  const StrokeSet full = extract(blank(40, 30, 0), {{"threshold", 128}});
  CHECK(samples(full) == 40u * 30u);
  for (const auto& st : full.strokes) CHECK(st.median.allFinite());
}
