// prior-register on images that were not drawn from the prior: 水 and 我 deformed as another hand
// would write them (ground truth known), 水 in LXGW WenKai, and the refusals.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/core/kinds/stroke_extractor.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "inklearn/registration/synth.hpp"
#include "inklearn/test/plugins.hpp"

namespace {

using inklearn::StrokeInput;
using inklearn::StrokeSet;

nlohmann::json prior(const std::string& hex) {
  return inklearn::read_json_file(std::string(INKLEARN_SOURCE_DIR) + "/tests/data/hanzi/" + hex + ".json");
}

StrokeSet extract(const StrokeInput& in) {
  static const auto registry = inklearn::test::registry_of({"prior-register"});
  return registry->create_as<inklearn::StrokeExtractor>("prior-register", nlohmann::json::object())->extract(in, {});
}

// Share of the extracted samples whose true label is their stroke.
double right_stroke_share(const StrokeSet& s, const inklearn::registration::Sample& truth) {
  long right = 0, all = 0;
  for (std::size_t k = 0; k < s.strokes.size(); ++k)
    for (Eigen::Index i = 0; i < s.strokes[k].samples.rows(); ++i) {
      const auto col = static_cast<std::size_t>(s.strokes[k].samples(i, 0));
      const auto row = static_cast<std::size_t>(s.strokes[k].samples(i, 1));
      const int label = truth.labels[row * static_cast<std::size_t>(truth.image.width) + col];
      all += label >= 0 ? 1 : 0;
      right += label == static_cast<int>(k) ? 1 : 0;
    }
  return static_cast<double>(right) / static_cast<double>(all);
}

}  // namespace

TEST_CASE("prior-register: another hand's 水 and 我 get the prior's strokes, in order and direction") {
  for (const std::string hex : {"6c34", "6211"}) {
    const nlohmann::json doc = prior(hex);
    const inklearn::glyph::Glyph g = inklearn::glyph::parse_glyph(doc);
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      INFO(hex << " seed " << seed);
      const inklearn::registration::Sample truth = inklearn::registration::another_hand(g, seed);
      const StrokeSet s = extract({truth.image, doc, hex});
      REQUIRE(s.strokes.size() == g.strokes.size());
      CHECK(right_stroke_share(s, truth) >= 0.95);
      std::vector<double> distance;  // per stroke: mean distance of the registered median to the true one
      for (std::size_t k = 0; k < s.strokes.size(); ++k) {
        INFO("stroke " << k + 1);
        const Eigen::MatrixXd& m = s.strokes[k].median;
        const Eigen::MatrixXd t = inklearn::glyph::to_sample_frame(truth.medians[k]);
        // Written the way the true median runs: its ends pair start with start and end with end.
        const Eigen::RowVector2d m0 = m.row(0), m1 = m.row(m.rows() - 1), t0 = t.row(0), t1 = t.row(t.rows() - 1);
        CHECK((m0 - t0).norm() + (m1 - t1).norm() < (m0 - t1).norm() + (m1 - t0).norm());
        // Near the true median: mean distance of the registered median's points to it.
        double sum = 0.0;
        for (Eigen::Index i = 0; i < m.rows(); ++i)
          sum += inklearn::glyph::distance_to_polyline(t, m.row(i).transpose());
        distance.push_back(sum / static_cast<double>(m.rows()));
        CHECK(distance.back() < 6.0);
      }
      std::sort(distance.begin(), distance.end());
      CHECK(distance[distance.size() / 2] < 3.0);  // the measure: the median over strokes
      CHECK(s.details.at("confidence").at("score").get<double>() >= 0.85);
    }
  }
}

TEST_CASE("prior-register: 水 in LXGW WenKai has the prior's four strokes") {
  std::filesystem::path font;
  try {
    font = inklearn::registration::lxgw_wenkai_font();
  } catch (const inklearn::DataError& e) {
    WARN("SKIPPED: " << e.what());
    return;
  }
  const inklearn::GrayImage image = inklearn::registration::render_font("水", font, 7);
  const StrokeSet s = extract({image, prior("6c34"), "lxgw"});
  CHECK(s.strokes.size() == 4);
}

TEST_CASE("prior-register: the wrong character's prior, no prior, a blank page are refused") {
  const inklearn::glyph::Glyph water = inklearn::glyph::parse_glyph(prior("6c34"));
  const inklearn::GrayImage image = inklearn::registration::another_hand(water, 5).image;
  CHECK_THROWS_AS(extract({image, prior("58a8"), "墨 for 水"}), inklearn::DataError);
  CHECK_THROWS_AS(extract({image, prior("4e00"), "一 for 水"}), inklearn::DataError);
  CHECK_THROWS_AS(extract({image, nullptr, "no prior"}), inklearn::DataError);
  inklearn::GrayImage blank = image;
  std::fill(blank.pixels.begin(), blank.pixels.end(), std::uint8_t{255});
  CHECK_THROWS_AS(extract({blank, prior("6c34"), "blank"}), inklearn::DataError);
}
