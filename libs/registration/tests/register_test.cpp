// register_prior on renderings made at test time: deformed priors (ground truth known), a known
// affine map, LXGW WenKai, the wrong character's prior and bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

#include "inklearn/core/errors.hpp"
#include "inklearn/glyph/package.hpp"
#include "inklearn/registration/registration.hpp"
#include "inklearn/registration/synth.hpp"
#include "test_data.hpp"

using namespace inklearn;
using namespace inklearn::registration;

namespace {

double ink_right(const Result& r, const std::vector<int>& truth) {
  int ink = 0, right = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] < 0) continue;
    ++ink;
    right += r.labels[i] == truth[i];
  }
  return static_cast<double>(right) / ink;
}

// Median over all registered median points of the distance to the true median of their stroke.
double median_distance(const Result& r, const std::vector<Eigen::MatrixXd>& truth) {
  std::vector<double> d;
  for (std::size_t s = 0; s < truth.size(); ++s) {
    for (Eigen::Index i = 0; i < r.medians[s].rows(); ++i) {
      d.push_back(glyph::distance_to_polyline(truth[s], r.medians[s].row(i).transpose()));
    }
  }
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

bool directions_right(const Result& r, const std::vector<Eigen::MatrixXd>& truth) {
  for (std::size_t s = 0; s < truth.size(); ++s) {
    const Eigen::RowVector2d a = r.medians[s].row(0), b = r.medians[s].bottomRows(1);
    const Eigen::RowVector2d ta = truth[s].row(0), tb = truth[s].bottomRows(1);
    if ((a - ta).norm() + (b - tb).norm() >= (a - tb).norm() + (b - ta).norm()) return false;
  }
  return true;
}

GrayImage blank(int n, std::uint8_t value) { return {n, n, std::vector<std::uint8_t>(n * n, value)}; }

}  // namespace

// Measured on these 6 characters x 3 seeds at strength 1 (bench/register/README.md has the 60):
// ink on the right stroke 0.91 (墨, seed 3: the two inner verticals of 罒 swap) to 1.0, mean
// 0.98; median distance <= 0.8 px.
TEST_CASE("deformed renderings of moderate strength are registered and labelled") {
  std::vector<double> rights;
  for (const char* hex : test::kCharacters) {
    const glyph::Glyph prior = test::character(hex);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      INFO(hex << " seed " << seed);
      const Sample sample = another_hand(prior, seed);
      const Result r = register_prior(prior, sample.image);
      REQUIRE(r.medians.size() == prior.medians.size());
      CHECK(r.accepted);
      CHECK(ink_right(r, sample.labels) > 0.88);
      CHECK(median_distance(r, sample.medians) < 1.5);
      CHECK(directions_right(r, sample.medians));
      rights.push_back(ink_right(r, sample.labels));
    }
  }
  double mean = 0;
  for (double v : rights) mean += v / static_cast<double>(rights.size());
  CHECK(mean > 0.96);
}

TEST_CASE("a known affine map of the prior is recovered") {
  glyph::Glyph moved = test::character("6c34");
  Eigen::Matrix2d a;
  a << 0.8, 0.12, -0.06, 0.9;
  const Eigen::Vector2d centre(512, 388), shift(40, -30);
  auto map = [&](const Eigen::Vector2d& p) -> Eigen::Vector2d { return centre + a * (p - centre) + shift; };
  for (auto& path : moved.strokes)
    for (auto& cmd : path)
      for (auto& p : cmd.points) p = map(p);
  for (auto& m : moved.medians)
    for (Eigen::Index i = 0; i < m.rows(); ++i) m.row(i) = map(m.row(i).transpose()).transpose();
  const glyph::PixelGlyph pixels = glyph::to_pixels(moved, 256, 256);
  const Result r = register_prior(test::character("6c34"), glyph::rasterise(pixels));
  CHECK(r.accepted);
  CHECK(median_distance(r, pixels.medians) < 1.0);
  CHECK(directions_right(r, pixels.medians));
}

TEST_CASE("the prior's own rendering is registered almost exactly") {
  const glyph::Glyph prior = test::character("58a8");
  const Sample same = another_hand(prior, 1, {.strength = 0.0});
  const Result r = register_prior(prior, same.image);
  CHECK(r.confidence.score > 0.9);
  CHECK(ink_right(r, same.labels) > 0.97);
  CHECK(median_distance(r, same.medians) < 0.8);
}

TEST_CASE("an LXGW WenKai rendering is accepted with the prior's strokes") {
  const glyph::Glyph prior = test::character("6c34");
  const GrayImage image = render_font(glyph::utf8_of(0x6c34), lxgw_wenkai_font(), 1);
  const Result r = register_prior(prior, image);
  CHECK(r.accepted);
  CHECK(r.medians.size() == 4);
  for (int count : r.stroke_pixels) CHECK(count > 200);
}

TEST_CASE("the wrong character's prior is refused") {
  const Sample water = another_hand(test::character("6c34"), 1);
  for (const char* hex : {"4e00", "4e59", "5341", "58a8", "6211"}) {
    INFO(hex);
    const Result r = register_prior(test::character(hex), water.image);
    CHECK_FALSE(r.accepted);
    CHECK(r.confidence.score < 0.65);
    CHECK_THROWS_AS(require_accepted(r), DataError);
  }
}

TEST_CASE("bad input is a DataError") {
  const glyph::Glyph prior = test::character("6c34");
  CHECK_THROWS_WITH(register_prior(prior, blank(128, 255)), Catch::Contains("no ink"));
  CHECK_THROWS_WITH(register_prior(prior, blank(128, 0)), Catch::Contains("mostly ink"));
  CHECK_THROWS_AS(register_prior(prior, GrayImage{}), DataError);
  glyph::Glyph none = prior;
  none.medians.clear();
  none.strokes.clear();
  CHECK_THROWS_WITH(register_prior(none, another_hand(prior, 1).image), Catch::Contains("no medians"));
  Options bad;
  bad.image_points = 2;
  CHECK_THROWS_AS(register_prior(prior, another_hand(prior, 1).image, bad), DataError);
}
