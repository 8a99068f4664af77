// Conformance of every discovered regressor plugin to kinds/regressor.hpp, on the model the
// character pipeline gives a regressor: the joint (t, u, v) mixture of a straight horizontal
// stroke written left to right, with its component timeline (method.md §3, §4). Contract: one
// finite mean and one symmetric positive semi-definite covariance per query, deterministic, the
// regressed path on the stroke and in writing order, and clear errors for bad queries.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "conformance.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/regressor.hpp"
#include "inklearn/core/mixture.hpp"
#include "inklearn/core/rng.hpp"
#include "inklearn/time_encoding/time_encoding.hpp"

namespace {

using inklearn::Mixture;
using inklearn::RegressionQuery;
using inklearn::RegressionResult;
using inklearn::conformance::registry;

// A horizontal stroke from u = 40 to u = 200 at v = 100 (2 px wide), two LINEAR components.
struct Stroke {
  Eigen::MatrixXd samples;
  Eigen::MatrixXd median;
  Mixture spatial;
  inklearn::TimeEncoding time;
  Mixture joint;
};

const Stroke& stroke() {
  static const Stroke s = [] {
    Stroke r;
    inklearn::Rng rng(3);
    r.samples.resize(400, 2);
    for (int i = 0; i < 400; ++i) r.samples.row(i) << 40.0 + 160.0 * rng.uniform(), 100.0 + 2.0 * rng.normal();
    r.median = (Eigen::MatrixXd(2, 2) << 40, 100, 200, 100).finished();
    const Eigen::Matrix2d cov = (Eigen::Matrix2d() << 530.0, 0.0, 0.0, 4.0).finished();
    r.spatial = Mixture(2, {Mixture::linear_component(0.5, Eigen::Vector2d(80, 100), cov),
                            Mixture::linear_component(0.5, Eigen::Vector2d(160, 100), cov)});
    r.time = inklearn::encode_time(r.samples, r.median, r.spatial, r.spatial.axis_coordinates(r.samples));
    r.joint = inklearn::joint_time_mixture(r.spatial, r.time.timeline);
    return r;
  }();
  return s;
}

RegressionQuery query(const Eigen::MatrixXd& t) {
  RegressionQuery q;
  q.model = &stroke().joint;
  q.input_dims = {0};
  q.output_dims = {1, 2};
  q.inputs = t;
  q.timeline = &stroke().time.timeline;
  return q;
}

Eigen::MatrixXd times(int n) {
  const double end = stroke().time.diagnostics.duration;
  return Eigen::VectorXd::LinSpaced(n, 0.05 * end, 0.95 * end);
}

RegressionResult predict(const std::string& id, const RegressionQuery& q) {
  return registry().create_as<inklearn::Regressor>(id, nlohmann::json::object())->predict(q);
}

}  // namespace

TEST_CASE("every regressor: a finite mean and a symmetric PSD covariance per query, deterministically") {
  for (const auto& id : inklearn::conformance::plugins_of(inklearn::PluginKind::kRegressor)) {
    INFO(id);
    const RegressionResult r = predict(id, query(times(50)));
    REQUIRE(r.mean.rows() == 50);
    REQUIRE(r.mean.cols() == 2);
    CHECK(r.mean.allFinite());
    REQUIRE(r.covariance.size() == 50);
    for (const auto& c : r.covariance) {
      REQUIRE(c.rows() == 2);
      REQUIRE(c.cols() == 2);
      CHECK(c.allFinite());
      CHECK((c - c.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + c.cwiseAbs().maxCoeff()));
      CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c).eigenvalues().minCoeff() >= -1e-9);
    }
    const RegressionResult again = predict(id, query(times(50)));
    CHECK(again.mean == r.mean);
  }
}

TEST_CASE("every regressor: the regressed path lies on the stroke and runs in its writing direction") {
  for (const auto& id : inklearn::conformance::plugins_of(inklearn::PluginKind::kRegressor)) {
    INFO(id);
    const RegressionResult r = predict(id, query(times(40)));
    CHECK((r.mean.col(1).array() - 100.0).abs().maxCoeff() < 3.0);  // on the stroke (v = 100 +- 2)
    CHECK(r.mean(0, 0) < 100.0);   // starts in the first half of the stroke (u = 40 .. 120)
    CHECK(r.mean(39, 0) > 140.0);  // ends in the second half (u = 120 .. 200)
    for (int i = 1; i < 40; ++i) CHECK(r.mean(i, 0) >= r.mean(i - 1, 0) - 0.5);  // left to right
  }
}

TEST_CASE("every regressor: clear errors for overlapping dimensions and non-finite inputs") {
  for (const auto& id : inklearn::conformance::plugins_of(inklearn::PluginKind::kRegressor)) {
    INFO(id);
    RegressionQuery overlap = query(times(5));
    overlap.output_dims = {0, 1};
    CHECK_THROWS_AS(predict(id, overlap), inklearn::ConfigError);
    Eigen::MatrixXd t = times(5);
    t(2, 0) = std::nan("");
    CHECK_THROWS_AS(predict(id, query(t)), inklearn::DataError);
  }
}
