// Tests of the "hanzi-strokes" plugin through the real plugin boundary (PluginRegistry) on the
// committed test characters, and its answers to bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/stroke_extractor.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "inklearn/test/plugins.hpp"
#include "test_data.hpp"

using Catch::Matchers::Contains;
using inklearn::DataError;
using inklearn::GrayImage;
using inklearn::StrokeInput;
using inklearn::StrokeSet;

namespace {

std::shared_ptr<inklearn::StrokeExtractor> make(const nlohmann::json& params = nlohmann::json::object()) {
  inklearn::PluginRegistry registry;
  registry.load_file(inklearn::test::plugin_file("hanzi-strokes"));
  return registry.create_as<inklearn::StrokeExtractor>("hanzi-strokes", params);
}

StrokeSet extract(const StrokeInput& in, const nlohmann::json& params = nlohmann::json::object()) {
  return make(params)->extract(in, inklearn::RunContext{});
}

StrokeInput character(const std::string& hex) {
  return {hanzi_test::load_png(hex + ".png"), hanzi_test::load_json(hex + ".json"), hex};
}

std::size_t ink_count(const GrayImage& im, int threshold) {
  std::size_t n = 0;
  for (auto p : im.pixels) n += p < threshold;
  return n;
}

double nearest_sample(const Eigen::MatrixXd& samples, const Eigen::Vector2d& p) {
  return std::sqrt((samples.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff());
}

// A one-stroke document whose outline is the square [u0, u1] x [v0, v1] of a 256 x 256 image.
nlohmann::json square_document(double u0, double v0, double u1, double v1) {
  auto x = [](double u) { return 4 * u; };
  auto y = [](double v) { return 900 - 4 * v; };
  const std::string path = "M " + std::to_string(x(u0)) + " " + std::to_string(y(v0)) + " L " + std::to_string(x(u1)) +
                           " " + std::to_string(y(v0)) + " L " + std::to_string(x(u1)) + " " + std::to_string(y(v1)) +
                           " L " + std::to_string(x(u0)) + " " + std::to_string(y(v1)) + " Z";
  return {{"strokes", {path}}, {"medians", {{{x(u0), y((v0 + v1) / 2)}, {x(u1), y((v0 + v1) / 2)}}}}};
}

GrayImage blank(int w, int h, std::uint8_t value = 255) {
  return GrayImage{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w * h), value)};
}

}  // namespace

TEST_CASE("水: 4 strokes in the data's order; their pixels add up to the ink; medians give the direction") {
  const StrokeInput in = character("6c34");
  const StrokeSet s = extract(in, {{"threshold", 128}});
  REQUIRE(s.strokes.size() == 4);
  CHECK(s.width == 256);
  CHECK(s.height == 256);
  std::size_t total = 0;
  for (const auto& st : s.strokes) {
    CHECK(st.samples.rows() > 300);
    total += static_cast<std::size_t>(st.samples.rows());
  }
  const std::size_t ink = ink_count(in.image, 128);
  CHECK(total <= ink);
  CHECK(total >= ink - ink / 200);  // at most 0.5 % of the ink is dropped as unexplained rim

  // Stroke 1 (the vertical hook) starts at the top, where its median starts (473, 814) in em units.
  const inklearn::Stroke& first = s.strokes[0];
  const Eigen::Vector2d start = first.median.row(0).transpose();
  CHECK(start.x() == Approx(473 / 4.0 - 0.5));
  CHECK(start.y() == Approx((900 - 814) / 4.0 - 0.5));
  CHECK(nearest_sample(first.samples, start) < 2.0);
  CHECK(first.median(first.median.rows() - 1, 1) > start.y() + 150);  // written top to bottom
  // The last stroke (the long falling stroke to the right) runs left to right.
  const Eigen::MatrixXd& last = s.strokes[3].median;
  CHECK(last(last.rows() - 1, 0) > last(0, 0) + 100);
  // Every sample of a stroke is close to that stroke's median (the stroke is a band around it).
  for (const auto& st : s.strokes) {
    double farthest = 0;
    for (Eigen::Index i = 0; i < st.samples.rows(); ++i)
      farthest = std::max(farthest, inklearn::glyph::distance_to_polyline(st.median, st.samples.row(i).transpose()));
    CHECK(farthest < 24.0);  // 水's widest place, the hook of stroke 1, reaches 20.4 px
  }
}

TEST_CASE("subsample keeps the pixels of a regular grid; Otsu's threshold is the default") {
  const StrokeInput in = character("6c34");
  const StrokeSet full = extract(in);
  const StrokeSet sub = extract(in, {{"subsample", 2}});
  REQUIRE(sub.strokes.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& s = sub.strokes[k].samples;
    CHECK((s.array() - 2 * (s.array() / 2).floor()).abs().maxCoeff() == 0.0);
    const double ratio = static_cast<double>(s.rows()) / static_cast<double>(full.strokes[k].samples.rows());
    CHECK(ratio == Approx(0.25).margin(0.03));
  }
}

TEST_CASE("overlapping outlines: every ink pixel of 我 and 墨 goes to exactly one stroke") {
  for (const char* hex : {"6211", "58a8"}) {
    INFO(hex);
    const StrokeInput in = character(hex);
    const StrokeSet s = extract(in, {{"threshold", 128}});
    CHECK(s.strokes.size() == in.stroke_data["strokes"].size());
    std::vector<int> owner(in.image.pixels.size(), 0);
    std::size_t total = 0;
    for (const auto& st : s.strokes)
      for (Eigen::Index i = 0; i < st.samples.rows(); ++i) {
        ++owner[static_cast<std::size_t>(st.samples(i, 1) * 256 + st.samples(i, 0))];
        ++total;
      }
    for (std::size_t i = 0; i < owner.size(); ++i) {
      CHECK(owner[i] <= 1);
      if (owner[i] == 1) CHECK(in.image.pixels[i] < 128);
    }
    CHECK(total >= ink_count(in.image, 128) * 995 / 1000);
  }
}

TEST_CASE("bad input: no stroke data, blank page, no ink, 1x1, malformed data") {
  const StrokeInput water = character("6c34");
  CHECK_THROWS_WITH(extract({water.image, nullptr, "水.png"}), Contains("水.png") && Contains("skeleton"));
  CHECK_THROWS_WITH(extract({blank(256, 256), water.stroke_data, "blank"}), Contains("no ink"));
  CHECK_THROWS_WITH(extract({blank(256, 256, 200), water.stroke_data, "gray"}, {{"threshold", 128}}),
                    Contains("no ink"));
  CHECK_THROWS_WITH(extract({blank(1, 1, 0), water.stroke_data, "1x1"}), Contains("does not match"));
  CHECK_THROWS_WITH(extract({blank(1, 1), water.stroke_data, "1x1"}), Contains("no ink"));
  CHECK_THROWS_WITH(extract({GrayImage{}, water.stroke_data, "empty"}), Contains("empty"));
  nlohmann::json broken = water.stroke_data;
  broken["medians"].erase(0);
  CHECK_THROWS_WITH(extract({water.image, broken, "水"}), Contains("4 strokes but 3 medians"));
  CHECK_THROWS_AS(extract({water.image, nlohmann::json::object(), "水"}), DataError);
}

TEST_CASE("stroke data that does not match the image is a DataError") {
  const StrokeInput water = character("6c34");
  const StrokeInput one = character("4e00");
  CHECK_THROWS_WITH(extract({one.image, water.stroke_data, "一 with 水"}), Contains("does not match"));
  CHECK_THROWS_WITH(extract({water.image, one.stroke_data, "水 with 一"}), Contains("does not match"));
  // All ink: the outlines are covered but most ink is outside them.
  CHECK_THROWS_WITH(extract({blank(256, 256, 0), water.stroke_data, "black"}), Contains("outside every stroke"));
}

TEST_CASE("a stroke of one pixel is a one-sample stroke; min_stroke_pixels can refuse it") {
  GrayImage img = blank(256, 256);
  img.pixels[100 * 256 + 50] = 0;
  const nlohmann::json doc = square_document(50, 100, 51, 101);
  const StrokeSet s = extract({img, doc, "dot"});
  REQUIRE(s.strokes.size() == 1);
  REQUIRE(s.strokes[0].samples.rows() == 1);
  CHECK(s.strokes[0].samples(0, 0) == 50);
  CHECK(s.strokes[0].samples(0, 1) == 100);
  CHECK(s.strokes[0].median.rows() == 2);
  CHECK(s.strokes[0].median.allFinite());
  CHECK_THROWS_WITH(extract({img, doc, "dot"}, {{"min_stroke_pixels", 2}}), Contains("fewer than min_stroke_pixels"));
  // With subsampling the single pixel (off the grid) is kept all the same.
  CHECK(extract({img, doc, "dot"}, {{"subsample", 4}}).strokes[0].samples.rows() == 1);
}

TEST_CASE("an extraction does not depend on the one before (the last one is kept per thread)") {
  StrokeInput in = character("6c34");
  const StrokeSet first = extract(in);
  const auto total = [](const StrokeSet& s) {
    Eigen::Index n = 0;
    for (const auto& st : s.strokes) n += st.samples.rows();
    return n;
  };
  CHECK(total(extract(in, {{"subsample", 2}})) < total(first));  // other settings: extracted again
  CHECK(total(extract(in)) == total(first));
  // One ink pixel turned to paper: the same image size and document, another image.
  const auto ink = std::find_if(in.image.pixels.begin(), in.image.pixels.end(), [](std::uint8_t p) { return p < 64; });
  REQUIRE(ink != in.image.pixels.end());
  *ink = 255;
  CHECK(total(extract(in)) == total(first) - 1);
  // Another document of the same image (one stroke less): rejected, not the kept strokes.
  StrokeInput fewer = character("6c34");
  fewer.stroke_data["strokes"].erase(fewer.stroke_data["strokes"].size() - 1);
  fewer.stroke_data["medians"].erase(fewer.stroke_data["medians"].size() - 1);
  CHECK_THROWS_AS(extract(fewer), DataError);
}
