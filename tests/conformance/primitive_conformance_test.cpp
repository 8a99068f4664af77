// Conformance of every discovered movement-primitive plugin to kinds/movement_primitive.hpp on a
// smooth 2-D writing movement: reproduction close to the demonstration, a new goal reached, the
// duration scaled by time_scale, deterministic learning, and clear errors for misuse.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "conformance.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/movement_primitive.hpp"

namespace {

using inklearn::MovementPrimitive;
using inklearn::RolloutSpec;
using inklearn::Trajectory;
using inklearn::conformance::registry;

// An S-shaped stroke over 1 s (300 steps), 120 x 80 px, starting and ending at rest.
Trajectory demo() {
  Trajectory d;
  const int n = 300;
  d.time = Eigen::VectorXd::LinSpaced(n, 0.0, 1.0);
  d.position.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double s = d.time[i], p = s * s * s * (10 - 15 * s + 6 * s * s);  // minimum-jerk phase
    d.position.row(i) << 40 + 120 * p, 100 + 40 * std::sin(2 * std::numbers::pi * p);
  }
  return d;
}

std::shared_ptr<MovementPrimitive> learnt(const std::string& id) {
  auto mp = registry().create_as<MovementPrimitive>(id, nlohmann::json::object());
  mp->learn(demo(), inklearn::RunContext{});
  return mp;
}

double rmse_to_demo(const Trajectory& r) {
  const Trajectory d = demo();
  double sum = 0.0;
  for (int i = 0; i < d.steps(); ++i) {  // the rollout at the demonstration's times (linear interpolation)
    const double t = d.time[i];
    Eigen::Index j = 1;
    while (j < r.steps() - 1 && r.time[j] < t) ++j;
    const double a = std::clamp((t - r.time[j - 1]) / (r.time[j] - r.time[j - 1]), 0.0, 1.0);
    const Eigen::RowVector2d p = (1 - a) * r.position.row(j - 1) + a * r.position.row(j);
    sum += (p - d.position.row(i)).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(d.steps()));
}

}  // namespace

TEST_CASE("every movement primitive: reproduces the demonstration within 2 % of its extent") {
  for (const auto& id : inklearn::conformance::plugins_of(inklearn::PluginKind::kMovementPrimitive)) {
    INFO(id);
    const Trajectory r = learnt(id)->rollout(RolloutSpec{});
    REQUIRE(r.steps() >= 2);
    CHECK(r.position.allFinite());
    CHECK(r.time[r.steps() - 1] == Approx(1.0).margin(0.02));
    CHECK(rmse_to_demo(r) < 0.02 * 120.0);
    CHECK((r.position.row(r.steps() - 1) - demo().position.row(299)).norm() < 0.01 * 120.0);
  }
}

TEST_CASE("every movement primitive: generalises to a new goal and a slower speed") {
  for (const auto& id : inklearn::conformance::plugins_of(inklearn::PluginKind::kMovementPrimitive)) {
    INFO(id);
    const auto mp = learnt(id);
    RolloutSpec spec;
    spec.goal = Eigen::Vector2d(180, 140);
    const Trajectory g = mp->rollout(spec);
    CHECK((g.position.row(g.steps() - 1).transpose() - spec.goal).norm() < 0.01 * 120.0);
    RolloutSpec slow;
    slow.time_scale = 2.0;
    const Trajectory s = mp->rollout(slow);
    CHECK(s.time[s.steps() - 1] == Approx(2.0).margin(0.04));
    CHECK((s.position.row(s.steps() - 1) - demo().position.row(299)).norm() < 0.01 * 120.0);
  }
}

TEST_CASE("every movement primitive: deterministic, and clear errors for misuse") {
  for (const auto& id : inklearn::conformance::plugins_of(inklearn::PluginKind::kMovementPrimitive)) {
    INFO(id);
    CHECK(learnt(id)->rollout({}).position == learnt(id)->rollout({}).position);
    CHECK(learnt(id)->parameters().is_object());
    auto fresh = registry().create_as<MovementPrimitive>(id, nlohmann::json::object());
    CHECK_THROWS_AS(fresh->rollout({}), inklearn::AlgorithmError);
    Trajectory two = demo();
    two.time = two.time.head(2).eval();
    two.position = two.position.topRows(2).eval();
    CHECK_THROWS_AS(fresh->learn(two, {}), inklearn::DataError);
    Trajectory nan = demo();
    nan.position(10, 1) = std::nan("");
    CHECK_THROWS_AS(fresh->learn(nan, {}), inklearn::DataError);
    Trajectory flat = demo();  // positions of 0 columns: refused by core before any plugin sees them
    flat.position = Eigen::MatrixXd(flat.steps(), 0);
    CHECK_THROWS_WITH(fresh->learn(flat, {}), Catch::Matchers::Contains("0 columns"));
  }
}
