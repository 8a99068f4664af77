// Conformance of every discovered stroke-extractor plugin to kinds/stroke_extractor.hpp on 水
// (tests/data/hanzi/6c34, rendered by the glyph package) with its stroke data: strokes whose
// samples are ink pixels inside the image and together cover the ink, medians of >= 2 finite
// points, deterministic; an image without ink is refused with a clear error.
#include <catch2/catch.hpp>

#include <string>

#include "conformance.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/core/kinds/stroke_extractor.hpp"
#include "inklearn/glyph/glyph.hpp"

namespace {

using inklearn::StrokeInput;
using inklearn::StrokeSet;
using inklearn::conformance::registry;

const StrokeInput& water_input() {
  static const StrokeInput in = [] {
    const std::string file = std::string(INKLEARN_SOURCE_DIR) + "/tests/data/hanzi/6c34.json";
    StrokeInput s;
    s.stroke_data = inklearn::read_json_file(file);
    s.image =
        inklearn::glyph::rasterise(inklearn::glyph::to_pixels(inklearn::glyph::parse_glyph(s.stroke_data), 256, 256));
    s.source = file;
    return s;
  }();
  return in;
}

StrokeSet extract(const std::string& id, const StrokeInput& in) {
  return registry().create_as<inklearn::StrokeExtractor>(id, nlohmann::json::object())->extract(in, {});
}

}  // namespace

TEST_CASE("every stroke extractor: ink samples inside the image that cover the ink, and valid medians") {
  const StrokeInput& in = water_input();
  long ink = 0;
  for (const auto p : in.image.pixels) ink += p < 128 ? 1 : 0;
  for (const auto& id : inklearn::conformance::plugins_of(inklearn::PluginKind::kStrokeExtractor)) {
    INFO(id);
    const StrokeSet s = extract(id, in);
    CHECK(s.width == 256);
    CHECK(s.height == 256);
    REQUIRE(!s.strokes.empty());
    long samples = 0, on_ink = 0;
    for (const auto& k : s.strokes) {
      REQUIRE(k.samples.cols() == 2);
      REQUIRE(k.median.rows() >= 2);
      CHECK(k.median.allFinite());
      for (Eigen::Index i = 0; i < k.samples.rows(); ++i) {
        const int col = static_cast<int>(std::lround(k.samples(i, 0))),
                  row = static_cast<int>(std::lround(k.samples(i, 1)));
        REQUIRE((col >= 0 && col < 256 && row >= 0 && row < 256));
        ++samples;
        on_ink += in.image.at(col, row) < 255 ? 1 : 0;
      }
    }
    CHECK(static_cast<double>(on_ink) >= 0.98 * static_cast<double>(samples));
    CHECK(static_cast<double>(samples) >= 0.8 * static_cast<double>(ink));
    const StrokeSet again = extract(id, in);
    REQUIRE(again.strokes.size() == s.strokes.size());
    for (std::size_t k = 0; k < s.strokes.size(); ++k) CHECK(again.strokes[k].samples == s.strokes[k].samples);
  }
}

TEST_CASE("every stroke extractor: an image without ink is refused with a clear error") {
  StrokeInput blank = water_input();
  std::fill(blank.image.pixels.begin(), blank.image.pixels.end(), std::uint8_t{255});
  for (const auto& id : inklearn::conformance::plugins_of(inklearn::PluginKind::kStrokeExtractor)) {
    INFO(id);
    try {
      extract(id, blank);
      FAIL("an image without ink gave strokes");
    } catch (const inklearn::Error& e) {
      CHECK(std::string(e.what()).size() > 10);
    }
  }
}
