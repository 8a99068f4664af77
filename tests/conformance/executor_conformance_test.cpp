// Conformance of every discovered executor plugin to kinds/executor.hpp: bad requests are refused
// before the plugin runs, a simple request gives a consistent, deterministic result with ink
// where the stroke was.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "conformance.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/executor.hpp"

namespace {

using namespace inklearn;
using inklearn::conformance::registry;

std::vector<std::string> executors() { return inklearn::conformance::plugins_of(PluginKind::kExecutor); }

ExecutionRequest line_request() {
  Trajectory t;
  const int n = 60;
  t.time = Eigen::VectorXd::LinSpaced(n, 0.0, 59.0);
  t.position.resize(n, 2);
  for (int i = 0; i < n; ++i) t.position.row(i) << 34 + i, 64;
  t.covariance.assign(n, 4.0 * Eigen::Matrix2d::Identity());
  ExecutionRequest q;
  q.strokes = {t};
  q.width = q.height = 128;
  q.paper.width = 0.06;
  return q;
}

}  // namespace

TEST_CASE("every executor refuses bad requests with a DataError or ConfigError") {
  for (const auto& id : executors()) {
    INFO(id);
    auto e = registry().create_as<Executor>(id, nlohmann::json::object());
    ExecutionRequest q = line_request();
    q.strokes.clear();
    CHECK_THROWS_AS(e->execute(q, RunContext{}), DataError);
    q = line_request();
    q.strokes[0].position(10, 0) = 500;  // off the canvas
    CHECK_THROWS_AS(e->execute(q, RunContext{}), DataError);
    q = line_request();
    q.strokes[0].time[5] = q.strokes[0].time[4];
    CHECK_THROWS_AS(e->execute(q, RunContext{}), DataError);
    q = line_request();
    q.paper.width = 0;
    CHECK_THROWS_AS(e->execute(q, RunContext{}), ConfigError);
    q = line_request();
    q.strokes[0].covariance.pop_back();
    CHECK_THROWS_AS(e->execute(q, RunContext{}), DataError);
  }
}

TEST_CASE("every executor writes a simple line deterministically, with ink along it") {
  for (const auto& id : executors()) {
    INFO(id);
    auto e = registry().create_as<Executor>(id, nlohmann::json::object());
    const ExecutionRequest q = line_request();
    const ExecutionResult a = e->execute(q, RunContext{}), b = e->execute(q, RunContext{});
    REQUIRE(a.strokes.size() == 1);
    CHECK(a.tip == b.tip);
    CHECK(a.written.pixels == b.written.pixels);
    CHECK(a.written.width == 128);
    CHECK(a.written.at(64, 64) < 128);    // on the line
    CHECK(a.written.at(64, 100) == 255);  // far from it
    CHECK(a.strokes[0].contact_fraction > 0.9);
  }
}
