// acagmm and fgmm, loaded as plugins: recovery of a known curved component, and straight data
// giving a LINEAR component with gmm's log-likelihood.
#include <catch2/catch.hpp>

#include <cmath>

#include <nlohmann/json.hpp>

#include "inklearn/core/curve_axis.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/core/rng.hpp"
#include "inklearn/test/plugins.hpp"

namespace {

using inklearn::AxisType;
using inklearn::FitResult;
using inklearn::MixtureModel;
using nlohmann::json;

const inklearn::PluginRegistry& registry() {
  static const auto reg = inklearn::test::registry_of({"acagmm", "fgmm", "gmm"});
  return *reg;
}

FitResult fit(const std::string& id, const json& params, const Eigen::MatrixXd& X) {
  inklearn::RunContext ctx;
  ctx.seed = 3;
  return registry().create_as<MixtureModel>(id, params)->fit(X, ctx);
}

/// A known component: parabola y2 = c y1^2 + b in the frame y = Q (x - T).
struct Truth {
  double c, b, angle;
  Eigen::Vector2d T;
  double sigma1, sigma2;
  Eigen::Matrix2d Q() const {
    Eigen::Matrix2d q;
    q << std::cos(angle), std::sin(angle), -std::sin(angle), std::cos(angle);
    return q;
  }
  Eigen::Vector2d axis_point(double s) const {  // image point at arc length s from the vertex
    const double z = inklearn::curve::abscissa_at_arc_length(c, s);
    return Q().transpose() * Eigen::Vector2d(z, c * z * z + b) + T;
  }
};

// Arc positions come in mirrored pairs (s, -s): AcaGMM's frame is the weighted PCA frame, which a
// randomly lopsided sample tilts by O(1/sqrt(N)) against the parabola's symmetry axis.
Eigen::MatrixXd sample(const Truth& t, int n, std::uint64_t seed) {
  inklearn::Rng rng(seed);
  Eigen::MatrixXd X(n, 2);
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    s = i % 2 == 0 ? std::sqrt(t.sigma1) * rng.normal() : -s;
    const double z = inklearn::curve::abscissa_at_arc_length(t.c, s);
    const Eigen::Vector2d normal = Eigen::Vector2d(-2.0 * t.c * z, 1.0).normalized();
    const Eigen::Vector2d y = Eigen::Vector2d(z, t.c * z * z + t.b) + std::sqrt(t.sigma2) * rng.normal() * normal;
    X.row(i) = (t.Q().transpose() * y + t.T).transpose();
  }
  return X;
}

// Largest distance from points of the true axis (|s| <= 2 sigma1) to the fitted component's axis.
double axis_error(const Truth& t, const inklearn::Component& k) {
  double worst = 0.0;
  const double half = 2.0 * std::sqrt(t.sigma1);
  for (int i = -20; i <= 20; ++i) {
    const Eigen::Vector2d y = k.rotation * (t.axis_point(half * i / 20.0) - k.translation);
    const auto p =
        inklearn::curve::project(k.curvature, k.offset, y[0], y[1], inklearn::curve::ProjectionRule::kNearest);
    worst = std::max(worst, p.distance[0]);
  }
  return worst;
}

}  // namespace

TEST_CASE("acagmm and fgmm with K = 1 recover c within 5 % and the axis within 0.5 px") {
  const Truth truth{0.012, 4.0, 0.6, Eigen::Vector2d(120, 90), 900.0, 2.25};
  const Eigen::MatrixXd X = sample(truth, 4000, 17);
  for (const char* id : {"acagmm", "fgmm"}) {
    INFO(id);
    const FitResult r = fit(id, {{"components", 1}}, X);
    REQUIRE(r.mixture.size() == 1);
    const inklearn::Component& k = r.mixture[0];
    CHECK(k.type == AxisType::kCurved);
    CHECK(std::abs(k.curvature) == Approx(truth.c).epsilon(0.05));
    CHECK(axis_error(truth, k) < 0.5);
    CHECK(k.sigma2 == Approx(truth.sigma2).epsilon(0.1));
    CHECK(r.axes.l1.size() == X.rows());
    CHECK(r.details["curved_components"] == 1);
  }
}

TEST_CASE("straight data gives a LINEAR component with gmm's log-likelihood (1e-6 relative)") {
  const Truth line{0.0, 0.0, -0.9, Eigen::Vector2d(50, 70), 1600.0, 4.0};
  const Eigen::MatrixXd X = sample(line, 3000, 23);
  const FitResult g = fit("gmm", {{"components", 1}}, X);
  const double reference = g.mixture.log_likelihood(X);
  for (const char* id : {"acagmm", "fgmm"}) {
    INFO(id);
    const FitResult r = fit(id, {{"components", 1}}, X);
    REQUIRE(r.mixture.size() == 1);
    CHECK(r.mixture[0].type == AxisType::kLinear);
    CHECK(r.mixture.log_likelihood(X) == Approx(reference).epsilon(1e-6));
    CHECK(r.mixture[0].covariance.isApprox(g.mixture[0].covariance, 1e-6));
  }
}

TEST_CASE("acagmm rejects non-2-D samples with a DataError naming the dimension") {
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(50, 3);
  inklearn::RunContext ctx;
  auto model = registry().create_as<MixtureModel>("acagmm", {{"components", 2}});
  CHECK_THROWS_AS(model->fit(X, ctx), inklearn::DataError);
  CHECK_THROWS_WITH(model->fit(X, ctx), Catch::Matchers::Contains("N x 2"));
}
