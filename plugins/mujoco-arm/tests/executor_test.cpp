// The mujoco-arm plugin through the executor interface: a straight stroke matches the brush
// renderer, runs are bit-identical, fast strokes are slowed down, bad input is refused clearly.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/executor.hpp"
#include "inklearn/core/kinds/renderer.hpp"
#include "inklearn/test/matchers.hpp"
#include "inklearn/test/plugins.hpp"

namespace {

using inklearn::test::MessageHas;
using namespace inklearn;
using Catch::Matchers::Contains;

const PluginRegistry& registry() {
  static const auto reg = test::registry_of({"mujoco-arm", "brush"});
  return *reg;
}

std::shared_ptr<Executor> arm_executor(const nlohmann::json& params = nlohmann::json::object()) {
  return registry().create_as<Executor>("mujoco-arm", params);
}

// A horizontal stroke on a 256 px canvas (12 cm paper: 0.47 mm/px), brush variance 6 px^2.
Trajectory straight(double u0, double u1, double v, int steps = 200) {
  Trajectory t;
  t.time.resize(steps);
  t.position.resize(steps, 2);
  for (int i = 0; i < steps; ++i) {
    const double a = i / (steps - 1.0);
    t.time[i] = a * (u1 - u0);  // one time unit per px of arc length, as the pipeline's
    t.position.row(i) << u0 + a * (u1 - u0), v;
    t.covariance.push_back(6.0 * Eigen::Matrix2d::Identity());
  }
  return t;
}

ExecutionRequest request(std::vector<Trajectory> strokes) {
  ExecutionRequest q;
  q.strokes = std::move(strokes);
  q.width = q.height = 256;
  q.seconds_per_unit = 0.47e-3 / 0.03;  // 30 mm/s
  return q;
}

double ink_iou(const GrayImage& a, const GrayImage& b) {
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const bool x = a.pixels[i] < 128, y = b.pixels[i] < 128;
    both += x && y;
    either += x || y;
  }
  return either ? static_cast<double>(both) / either : 1.0;
}

}  // namespace

TEST_CASE("a straight stroke written by the arm matches the brush-model rendering") {
  const ExecutionRequest q = request({straight(50, 200, 100)});
  const ExecutionResult r = arm_executor()->execute(q, RunContext{});
  const GrayImage rendered = registry().create_as<Renderer>("brush", {})->render(RenderRequest{q.strokes, 256, 256});
  const double iou = ink_iou(r.written, rendered);
  INFO("ink IoU " << iou);
  CHECK(iou >= 0.85);
  REQUIRE(r.strokes.size() == 1);
  const ExecutedStroke& s = r.strokes[0];
  CHECK(s.contact_fraction >= 0.99);
  CHECK(s.tracking_rmse < 0.2e-3);
  CHECK(s.time_scale == 1.0);
  CHECK(s.seconds == Approx(150 * q.seconds_per_unit).epsilon(0.02));
  // Pressed width in the stroke: 2 sqrt(3 x 6) = 8.5 px.
  double width = 0.0;
  for (Eigen::Index k = (s.first + s.last) / 2 - 20; k < (s.first + s.last) / 2 + 20; ++k) width += r.width[k] / 40;
  CHECK(width == Approx(2 * std::sqrt(18.0)).epsilon(0.05));
  // The calibration table is part of the result.
  CHECK(r.calibration.rows() == 8);
  CHECK(r.calibration.cols() == 4);
}

TEST_CASE("the same request gives bit-identical executed trajectories") {
  const ExecutionRequest q = request({straight(40, 120, 60), straight(60, 180, 180)});
  RunContext ctx;
  ctx.seed = 5;
  const ExecutionResult a = arm_executor()->execute(q, ctx), b = arm_executor()->execute(q, ctx);
  CHECK(a.steps() == b.steps());
  CHECK(a.tip == b.tip);
  CHECK(a.joint_position == b.joint_position);
  CHECK(a.joint_velocity == b.joint_velocity);
  CHECK(a.pressure == b.pressure);
  CHECK(a.written.pixels == b.written.pixels);
  // Contact is held in both strokes and lost between them (the brush lifts off).
  CHECK(a.strokes[1].contact_fraction >= 0.99);
  const Eigen::Index between = (a.strokes[0].last + a.strokes[1].first) / 2;
  CHECK(a.contact[between] == 0);
  CHECK(a.stroke[between] == -1);
}

TEST_CASE("a stroke faster than the joints can follow is slowed down and says so") {
  ExecutionRequest q = request({straight(20, 236, 128)});
  q.seconds_per_unit = 0.47e-3 / 3.0;  // 3 m/s
  const ExecutionResult r = arm_executor()->execute(q, RunContext{});
  const ExecutedStroke& s = r.strokes[0];
  CHECK(s.time_scale > 1.5);
  CHECK_THAT(s.note, Contains("slowed down"));
  CHECK(s.seconds == Approx(216 * q.seconds_per_unit * s.time_scale).epsilon(0.02));
  for (Eigen::Index j = 0; j < 6; ++j) CHECK(r.joint_velocity.col(j).cwiseAbs().maxCoeff() <= r.velocity_limits[j]);
  CHECK(s.contact_fraction >= 0.99);
}

TEST_CASE("an unreachable paper placement is a DataError") {
  ExecutionRequest q = request({straight(50, 200, 100)});
  q.paper.centre = Eigen::Vector2d(1.2, 0.0);
  CHECK_THROWS_MATCHES(arm_executor()->execute(q, RunContext{}), DataError, MessageHas({"cannot reach the paper"}));
}

TEST_CASE("a trajectory off the paper is a DataError naming the stroke and step") {
  const ExecutionRequest q = request({straight(50, 200, 100), straight(100, 300, 40)});
  CHECK_THROWS_MATCHES(arm_executor()->execute(q, RunContext{}), DataError, MessageHas({"stroke 2 leaves the paper"}));
}

TEST_CASE("a corrupt MJCF file is refused when the plugin is created") {
  const auto file = std::filesystem::temp_directory_path() / "inklearn-corrupt-arm.xml";
  std::ofstream(file) << "<mujoco><worldbody><body name='a'><geom size='1'/></worldbody>";
  CHECK_THROWS_MATCHES(arm_executor({{"model", file.string()}}), ConfigError, MessageHas({"MuJoCo cannot load"}));
  std::filesystem::remove(file);
  CHECK_THROWS_MATCHES(arm_executor({{"model", "/nonexistent/arm.xml"}}), ConfigError, MessageHas({"cannot open"}));
}
