// Conformance of every discovered renderer plugin to kinds/renderer.hpp: a straight stroke is
// drawn where it is (ink on the line, paper away from it), the canvas has the requested size, no
// stroke leaves white paper, rendering is deterministic, and a malformed request is refused.
#include <catch2/catch.hpp>

#include <string>

#include "conformance.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/renderer.hpp"

namespace {

using inklearn::GrayImage;
using inklearn::RenderRequest;
using inklearn::Trajectory;
using inklearn::conformance::registry;

// A horizontal stroke from (30, 50) to (170, 50), covariance diag(9, 9) (a ~6 px wide brush).
RenderRequest line() {
  Trajectory t;
  const int n = 141;
  t.time = Eigen::VectorXd::LinSpaced(n, 0.0, 1.0);
  t.position.resize(n, 2);
  for (int i = 0; i < n; ++i) t.position.row(i) << 30.0 + i, 50.0;
  t.covariance.assign(n, (Eigen::Matrix2d() << 9.0, 0.0, 0.0, 9.0).finished());
  return {{t}, 200, 100};
}

GrayImage render(const std::string& id, const RenderRequest& r) {
  return registry().create_as<inklearn::Renderer>(id, nlohmann::json::object())->render(r);
}

}  // namespace

TEST_CASE("every renderer: ink on the stroke, paper away from it, the requested canvas") {
  for (const auto& id : inklearn::conformance::plugins_of(inklearn::PluginKind::kRenderer)) {
    INFO(id);
    const GrayImage img = render(id, line());
    REQUIRE(img.width == 200);
    REQUIRE(img.height == 100);
    REQUIRE(img.pixels.size() == 200u * 100u);
    for (int u = 40; u <= 160; u += 10) CHECK(img.at(u, 50) < 128);
    CHECK(img.at(100, 10) == 255);
    CHECK(img.at(100, 90) == 255);
    CHECK(img.at(5, 50) == 255);
    CHECK(img.at(195, 50) == 255);
    CHECK(render(id, line()).pixels == img.pixels);
    const GrayImage blank = render(id, RenderRequest{{}, 64, 32});
    CHECK(blank.width == 64);
    CHECK(std::all_of(blank.pixels.begin(), blank.pixels.end(), [](std::uint8_t p) { return p == 255; }));
  }
}

TEST_CASE("every renderer: a malformed request is refused with a clear error") {
  for (const auto& id : inklearn::conformance::plugins_of(inklearn::PluginKind::kRenderer)) {
    INFO(id);
    RenderRequest missing = line();
    missing.strokes[0].covariance.pop_back();
    CHECK_THROWS_AS(render(id, missing), inklearn::DataError);
    RenderRequest empty_canvas = line();
    empty_canvas.width = 0;
    CHECK_THROWS_AS(render(id, empty_canvas), inklearn::Error);
  }
}
