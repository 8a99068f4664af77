// Conformance of every discovered metric plugin to kinds/metric.hpp on 水 and distortions of it:
// an identical pair scores the metric's ideal() (for an unbounded metric, better than any
// distorted pair), a distorted pair scores worse in the metric's
// direction (more so for a stronger distortion), values are deterministic, an unavailable value
// says why, and images of different sizes are refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "conformance.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/metric.hpp"
#include "inklearn/glyph/glyph.hpp"

namespace {

using inklearn::GrayImage;
using inklearn::Metric;
using inklearn::conformance::registry;

GrayImage water_image() {
  const auto g = inklearn::glyph::load_glyph(std::string(INKLEARN_SOURCE_DIR) + "/tests/data/hanzi/6c34.json");
  return inklearn::glyph::rasterise(inklearn::glyph::to_pixels(g, 128, 128));
}

// The image moved right by `dx` pixels (paper enters from the left).
GrayImage shifted(const GrayImage& img, int dx) {
  GrayImage out = img;
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width; ++c)
      out.pixels[static_cast<std::size_t>(r * img.width + c)] = c >= dx ? img.at(c - dx, r) : 255;
  return out;
}

// True when a is better than b in direction d (strictly).
bool better(inklearn::MetricDirection d, double a, double b) {
  return d == inklearn::MetricDirection::kHigherIsBetter ? a > b : a < b;
}

}  // namespace

TEST_CASE("every metric: ideal() for identical images, worse for distorted ones, deterministic") {
  const GrayImage ref = water_image(), near = shifted(ref, 1), far = shifted(ref, 6);
  for (const auto& id : inklearn::conformance::plugins_of(inklearn::PluginKind::kMetric)) {
    INFO(id);
    const auto m = registry().create_as<Metric>(id, nlohmann::json::object());
    CHECK(!m->name().empty());
    const inklearn::MetricValue same = m->evaluate(ref, ref);
    if (!same.available) {  // e.g. a learnt metric without its model: never a made-up number
      CHECK(std::isnan(same.value));
      CHECK(same.reason.size() > 10);
      continue;
    }
    const double v_near = m->evaluate(ref, near).value, v_far = m->evaluate(ref, far).value;
    if (std::isinf(m->ideal()))  // unbounded (PSNR: +inf for identical images; IFC: finite, above any other)
      CHECK((same.value == m->ideal() || better(m->direction(), same.value, v_near)));
    else
      CHECK(same.value == Approx(m->ideal()).margin(1e-6));
    CHECK(std::isfinite(v_near));
    CHECK(std::isfinite(v_far));
    CHECK(better(m->direction(), same.value, v_near));
    CHECK(better(m->direction(), v_near, v_far));
    CHECK(m->evaluate(ref, far).value == v_far);
  }
}

TEST_CASE("every metric: images of different sizes are refused") {
  const GrayImage ref = water_image();
  GrayImage small = ref;
  small.width = 64;
  small.pixels.resize(64u * 128u);
  for (const auto& id : inklearn::conformance::plugins_of(inklearn::PluginKind::kMetric)) {
    INFO(id);
    CHECK_THROWS_AS(registry().create_as<Metric>(id, nlohmann::json::object())->evaluate(ref, small),
                    inklearn::DataError);
  }
}
