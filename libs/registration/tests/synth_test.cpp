// The test-set generators: determinism, ground truth and the font rendering.
#include <catch2/catch.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/glyph/package.hpp"
#include "inklearn/registration/synth.hpp"
#include "test_data.hpp"

using namespace inklearn;
using namespace inklearn::registration;

TEST_CASE("another_hand is deterministic from its seed and labels every ink pixel") {
  const glyph::Glyph prior = test::character("6211");
  const Sample a = another_hand(prior, 7);
  const Sample b = another_hand(prior, 7);
  const Sample c = another_hand(prior, 8);
  CHECK(a.image.pixels == b.image.pixels);
  CHECK(a.image.pixels != c.image.pixels);
  REQUIRE(a.labels.size() == a.image.pixels.size());
  std::vector<int> per_stroke(prior.strokes.size(), 0);
  int mismatched = 0;
  for (std::size_t i = 0; i < a.labels.size(); ++i) {
    mismatched += (a.image.pixels[i] < 128) != (a.labels[i] >= 0);
    if (a.labels[i] >= 0) ++per_stroke[static_cast<std::size_t>(a.labels[i])];
  }
  CHECK(mismatched == 0);
  for (int n : per_stroke) CHECK(n > 0);
  CHECK(a.medians.size() == prior.medians.size());
}

TEST_CASE("strength 0 is the prior itself; the deformation grows with the strength") {
  const glyph::Glyph prior = test::character("6c34");
  const glyph::PixelGlyph pixels = glyph::to_pixels(prior, 256, 256);
  const Sample same = another_hand(prior, 3, {.strength = 0.0});
  CHECK(same.image.pixels == glyph::rasterise(pixels).pixels);
  CHECK((same.medians[1] - pixels.medians[1]).norm() < 1e-9);
  double move1 = 0, move2 = 0;
  const Sample s1 = another_hand(prior, 3, {.strength = 1.0});
  const Sample s2 = another_hand(prior, 3, {.strength = 2.0});
  for (std::size_t s = 0; s < prior.medians.size(); ++s) {
    move1 += (s1.medians[s] - pixels.medians[s]).norm();
    move2 += (s2.medians[s] - pixels.medians[s]).norm();
  }
  CHECK(move1 > 1.0);
  CHECK(move2 > 1.5 * move1);
  CHECK_THROWS_AS(another_hand(prior, 1, {.image_size = 4}), DataError);
}

TEST_CASE("render_font draws the character near the centre at the drawn size") {
  const GrayImage image = render_font(glyph::utf8_of(0x6c34), lxgw_wenkai_font(), 5);
  REQUIRE(image.width == 256);
  int ink = 0;
  double cu = 0, cv = 0;
  for (int r = 0; r < image.height; ++r)
    for (int c = 0; c < image.width; ++c)
      if (image.at(c, r) < 128) ++ink, cu += c, cv += r;
  CHECK(ink > 2000);
  CHECK(std::abs(cu / ink - 128) < 40);
  CHECK(std::abs(cv / ink - 128) < 40);
  CHECK(render_font(glyph::utf8_of(0x6c34), lxgw_wenkai_font(), 5).pixels == image.pixels);
  CHECK_THROWS_AS(render_font("x", "/nonexistent.ttf", 1), DataError);
}
