// The glyph renderer against the reference renders (cairo, see tests/data/hanzi/README.md) of the
// committed test characters: ink IoU >= 0.99 and a small mean gray difference.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

#include "inklearn/glyph/glyph.hpp"
#include "test_data.hpp"

namespace g = inklearn::glyph;

TEST_CASE("the renderer reproduces the reference PNGs of the test characters") {
  for (const char* hex : {"4e00", "4e59", "5341", "6c34", "6211", "58a8"}) {
    INFO("character " << hex);
    const inklearn::GrayImage ref = hanzi_test::load_png(std::string(hex) + ".png");
    const g::Glyph glyph = g::load_glyph(hanzi_test::data_path(std::string(hex) + ".json"));
    const inklearn::GrayImage img = g::rasterise(g::to_pixels(glyph, ref.width, ref.height));
    CHECK(g::ink_iou(img, ref) >= 0.99);
    double diff = 0;
    for (std::size_t i = 0; i < ref.pixels.size(); ++i) diff += std::abs(int(img.pixels[i]) - int(ref.pixels[i]));
    CHECK(diff / static_cast<double>(ref.pixels.size()) < 1.0);  // gray levels per pixel
  }
}

TEST_CASE("the flipped y axis is required: without it the render does not match") {
  const inklearn::GrayImage ref = hanzi_test::load_png("6c34.png");
  g::Glyph glyph = g::load_glyph(hanzi_test::data_path("6c34.json"));
  for (g::Path& p : glyph.strokes)
    for (g::PathCommand& c : p)
      for (Eigen::Vector2d& q : c.points) q.y() = g::kEmTop - 124 - q.y();  // mirror the em box vertically
  CHECK(g::ink_iou(g::rasterise(g::to_pixels(glyph, 256, 256)), ref) < 0.5);
}
