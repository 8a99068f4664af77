// Tests of the "gmr" plugin through the real plugin boundary (PluginRegistry), against answers
// computed independently: closed-form Gaussian conditionals (with explicit inverses) and brute-force
// quadrature of the joint density p(x, y) evaluated by core's Mixture.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/regressor.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/core/mixture.hpp"
#include "inklearn/test/plugins.hpp"

using inklearn::Mixture;
using inklearn::RegressionQuery;
using inklearn::RegressionResult;

namespace {

std::shared_ptr<inklearn::Regressor> make_gmr(const nlohmann::json& params = nlohmann::json::object()) {
  inklearn::PluginRegistry registry;
  registry.load_file(inklearn::test::plugin_file("gmr"));
  return registry.create_as<inklearn::Regressor>("gmr", params);
}

struct Conditional {
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
};

// Closed-form Gaussian conditional p(x_O | x_I = x) with an explicit inverse.
Conditional gaussian_conditional(const Eigen::VectorXd& mu, const Eigen::MatrixXd& s, const std::vector<int>& in,
                                 const std::vector<int>& out, const Eigen::VectorXd& x, double reg = 0.0) {
  Eigen::MatrixXd s_ii = s(in, in);
  s_ii.diagonal().array() += reg;
  const Eigen::MatrixXd gain = s(out, in) * s_ii.inverse();
  return {mu(out) + gain * (x - mu(in)), s(out, out) - gain * s(in, out)};
}

Eigen::MatrixXd spd(int d, unsigned seed) {
  std::srand(seed);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(d, d);
  return a * a.transpose() + 0.5 * Eigen::MatrixXd::Identity(d, d);
}

RegressionQuery query(const Mixture& m, std::vector<int> in, std::vector<int> out, Eigen::MatrixXd x) {
  RegressionQuery q;
  q.model = &m;
  q.input_dims = std::move(in);
  q.output_dims = std::move(out);
  q.inputs = std::move(x);
  return q;
}

// A 3-component mixture on (t, x, y) whose components overlap in t.
Mixture overlapping_mixture() {
  Eigen::MatrixXd s0(3, 3), s1(3, 3), s2(3, 3);
  s0 << 1.0, 0.6, -0.2, 0.6, 1.5, 0.3, -0.2, 0.3, 0.8;
  s1 << 0.7, -0.4, 0.25, -0.4, 1.0, -0.1, 0.25, -0.1, 0.6;
  s2 << 1.2, 0.2, 0.5, 0.2, 0.5, 0.1, 0.5, 0.1, 1.1;
  return Mixture(3, {Mixture::linear_component(0.3, Eigen::Vector3d(0.0, 0.0, 1.0), s0),
                     Mixture::linear_component(0.45, Eigen::Vector3d(1.2, 2.0, -1.0), s1),
                     Mixture::linear_component(0.25, Eigen::Vector3d(2.0, -1.0, 0.5), s2)});
}

// Brute-force moments of p(x, y | t) by trapezoid quadrature of core's joint log-density over a
// box covering every component by more than 8 standard deviations.
Conditional quadrature_moments_2d(const Mixture& m, double t) {
  const int n = 481;
  const double lo = -12.0, hi = 12.0, step = (hi - lo) / (n - 1);
  Eigen::MatrixXd pts(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) pts.row(i * n + j) << t, lo + i * step, lo + j * step;
  const Eigen::ArrayXd p = m.log_density(pts).array().exp();
  double mass = 0;
  Eigen::Vector2d first = Eigen::Vector2d::Zero();
  Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
  for (int r = 0; r < n * n; ++r) {
    const Eigen::Vector2d v = pts.row(r).tail<2>().transpose();
    mass += p[r];
    first += p[r] * v;
    second += p[r] * v * v.transpose();
  }
  Conditional c;
  c.mean = first / mass;
  c.cov = second / mass - c.mean * c.mean.transpose();
  return c;
}

}  // namespace

TEST_CASE("GMR of a single Gaussian equals the closed-form conditional") {
  const auto gmr = make_gmr({{"reg", 0.0}});
  const Eigen::MatrixXd s = spd(3, 7);
  const Eigen::Vector3d mu(0.5, -1.0, 2.0);
  const Mixture m(3, {Mixture::linear_component(1.0, mu, s)});
  Eigen::MatrixXd t(5, 1);
  t << -3.0, -0.5, 0.5, 1.0, 10.0;
  const RegressionResult r = gmr->predict(query(m, {0}, {1, 2}, t));
  REQUIRE(r.mean.rows() == 5);
  REQUIRE(r.mean.cols() == 2);
  REQUIRE(r.covariance.size() == 5);
  for (int i = 0; i < 5; ++i) {
    const Conditional c = gaussian_conditional(mu, s, {0}, {1, 2}, t.row(i).transpose());
    CHECK((r.mean.row(i).transpose() - c.mean).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((r.covariance[static_cast<std::size_t>(i)] - c.cov).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("GMR conditions on two inputs in any order and predicts outputs in the order asked") {
  const auto gmr = make_gmr({{"reg", 0.0}});
  const Eigen::MatrixXd s = spd(4, 11);
  const Eigen::Vector4d mu(1.0, 2.0, -3.0, 0.25);
  const Mixture m(4, {Mixture::linear_component(1.0, mu, s)});
  Eigen::MatrixXd x(3, 2);
  x << 0.1, 3.0, -2.0, 1.5, 4.0, -1.0;
  const std::vector<int> in{3, 1}, out{2, 0};
  const RegressionResult r = gmr->predict(query(m, in, out, x));
  for (int i = 0; i < 3; ++i) {
    const Conditional c = gaussian_conditional(mu, s, in, out, x.row(i).transpose());
    CHECK((r.mean.row(i).transpose() - c.mean).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((r.covariance[static_cast<std::size_t>(i)] - c.cov).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("reg is added to the input block before conditioning") {
  const double reg = 0.5;
  const auto gmr = make_gmr({{"reg", reg}});
  const Eigen::MatrixXd s = spd(3, 3);
  const Eigen::Vector3d mu(0.0, 1.0, -1.0);
  const Mixture m(3, {Mixture::linear_component(1.0, mu, s)});
  Eigen::MatrixXd t(1, 1);
  t << 1.7;
  const RegressionResult r = gmr->predict(query(m, {0}, {1, 2}, t));
  const Conditional c = gaussian_conditional(mu, s, {0}, {1, 2}, t.row(0).transpose(), reg);
  CHECK((r.mean.row(0).transpose() - c.mean).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((r.covariance[0] - c.cov).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("two well separated components give each component's conditional away from the boundary") {
  const auto gmr = make_gmr({{"reg", 0.0}});
  const Eigen::MatrixXd s0 = spd(3, 21), s1 = spd(3, 22);
  const Eigen::Vector3d mu0(0.0, 1.0, 2.0), mu1(60.0, -5.0, 3.0);
  const Mixture m(3, {Mixture::linear_component(0.4, mu0, s0), Mixture::linear_component(0.6, mu1, s1)});
  Eigen::MatrixXd t(6, 1);
  t << -1.0, 0.0, 1.5, 58.5, 60.0, 61.0;
  const RegressionResult r = gmr->predict(query(m, {0}, {1, 2}, t));
  for (int i = 0; i < 6; ++i) {
    const bool first = t(i, 0) < 30.0;
    const Conditional c = gaussian_conditional(first ? mu0 : mu1, first ? s0 : s1, {0}, {1, 2}, t.row(i).transpose());
    CHECK((r.mean.row(i).transpose() - c.mean).cwiseAbs().maxCoeff() < 1e-10);
    CHECK((r.covariance[static_cast<std::size_t>(i)] - c.cov).cwiseAbs().maxCoeff() < 1e-10);
  }
}

TEST_CASE("the law-of-total-variance covariance matches brute-force quadrature of the mixture") {
  const auto gmr = make_gmr({{"reg", 0.0}});
  const Mixture m = overlapping_mixture();
  Eigen::MatrixXd t(4, 1);
  t << 0.3, 0.9, 1.4, 2.2;
  const RegressionResult r = gmr->predict(query(m, {0}, {1, 2}, t));
  for (int i = 0; i < 4; ++i) {
    const Conditional c = quadrature_moments_2d(m, t(i, 0));
    CHECK((r.mean.row(i).transpose() - c.mean).cwiseAbs().maxCoeff() < 1e-8);
    CHECK((r.covariance[static_cast<std::size_t>(i)] - c.cov).cwiseAbs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("conditioning on two inputs of a mixture matches brute-force quadrature") {
  const auto gmr = make_gmr({{"reg", 0.0}});
  const Mixture m = overlapping_mixture();
  Eigen::MatrixXd x(3, 2);
  x << 0.5, 0.5, 1.0, 1.5, 1.8, -0.5;
  const RegressionResult r = gmr->predict(query(m, {0, 1}, {2}, x));
  for (int i = 0; i < 3; ++i) {
    const int n = 2001;
    const double lo = -10.0, step = 20.0 / (n - 1);
    Eigen::MatrixXd pts(n, 3);
    for (int j = 0; j < n; ++j) pts.row(j) << x(i, 0), x(i, 1), lo + j * step;
    const Eigen::ArrayXd p = m.log_density(pts).array().exp();
    const Eigen::ArrayXd y = pts.col(2).array();
    const double mass = p.sum(), mean = (p * y).sum() / mass;
    const double var = (p * (y - mean).square()).sum() / mass;
    CHECK(std::abs(r.mean(i, 0) - mean) < 1e-8);
    CHECK(std::abs(r.covariance[static_cast<std::size_t>(i)](0, 0) - var) < 1e-8);
  }
}

TEST_CASE("calinon-h2 covariance is the sum of squared responsibilities times the conditionals") {
  const auto gmr = make_gmr({{"reg", 0.0}, {"covariance", "calinon-h2"}});
  const Mixture m = overlapping_mixture();
  // Responsibilities from core's own density code on the t-marginal.
  std::vector<inklearn::Component> marginal;
  for (const auto& c : m.components())
    marginal.push_back(Mixture::linear_component(c.weight, c.mean.head<1>(), c.covariance.topLeftCorner<1, 1>()));
  const Mixture mt(1, marginal);
  Eigen::MatrixXd t(3, 1);
  t << 0.2, 1.1, 2.5;
  const Eigen::MatrixXd h = mt.responsibilities(t);
  const RegressionResult r = gmr->predict(query(m, {0}, {1, 2}, t));
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (int k = 0; k < m.size(); ++k) {
      const Conditional c = gaussian_conditional(m[k].mean, m[k].covariance, {0}, {1, 2}, t.row(i).transpose());
      mean += h(i, k) * c.mean;
      cov += h(i, k) * h(i, k) * c.cov;
    }
    CHECK((r.mean.row(i).transpose() - mean).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((r.covariance[static_cast<std::size_t>(i)] - cov).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("min_weight drops components far below the dominant one") {
  const Mixture m = overlapping_mixture();
  Eigen::MatrixXd t(1, 1);
  t << -1.5;  // component 0 dominates; the others have responsibilities of a few percent or less
  const auto exact = make_gmr({{"reg", 0.0}})->predict(query(m, {0}, {1, 2}, t));
  const auto pruned = make_gmr({{"reg", 0.0}, {"min_weight", 0.2}})->predict(query(m, {0}, {1, 2}, t));
  const Conditional c0 = gaussian_conditional(m[0].mean, m[0].covariance, {0}, {1, 2}, t.row(0).transpose());
  CHECK((pruned.mean.row(0).transpose() - c0.mean).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((pruned.covariance[0] - c0.cov).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((exact.mean.row(0).transpose() - c0.mean).cwiseAbs().maxCoeff() > 1e-3);
}

TEST_CASE("bad dimensions and curved components are refused with clear messages") {
  const auto gmr = make_gmr();
  const Mixture m = overlapping_mixture();
  Eigen::MatrixXd t(2, 1);
  t << 0.0, 1.0;
  using Catch::Matchers::Contains;
  CHECK_THROWS_MATCHES(gmr->predict(query(m, {3}, {1}, t)), inklearn::ConfigError,
                       Catch::Matchers::Message("regression: input dimension 3 is outside the model's 0..2"));
  CHECK_THROWS_MATCHES(gmr->predict(query(m, {0}, {0, 1}, t)), inklearn::ConfigError,
                       Catch::Matchers::Message("regression: dimension 0 is both input and output or repeated"));
  CHECK_THROWS_MATCHES(gmr->predict(query(m, {0}, {-1}, t)), inklearn::ConfigError,
                       Catch::Matchers::Message("regression: output dimension -1 is outside the model's 0..2"));
  CHECK_THROWS_MATCHES(gmr->predict(query(m, {}, {1}, t)), inklearn::ConfigError,
                       Catch::Matchers::Message("regression: input_dims and output_dims must both be non-empty"));
  CHECK_THROWS_MATCHES(gmr->predict(query(m, {0, 1}, {2}, t)), inklearn::DataError,
                       Catch::Matchers::Message("regression: queries have 1 columns, expected 2"));

  Mixture curved(2, {Mixture::linear_component(0.5, Eigen::Vector2d(0, 0), Eigen::Matrix2d::Identity()),
                     Mixture::linear_component(0.5, Eigen::Vector2d(3, 0), Eigen::Matrix2d::Identity())});
  curved.components()[1].type = inklearn::AxisType::kCurved;
  curved.components()[1].curvature = 0.1;
  CHECK_THROWS_AS(gmr->predict(query(curved, {0}, {1}, t)), inklearn::ConfigError);
  CHECK_THROWS_WITH(gmr->predict(query(curved, {0}, {1}, t)),
                    Contains("plugin 'gmr@1.0.0' predict: gmr: component 1 of 2 is CURVED"));
}

TEST_CASE("unknown and out-of-range parameters are rejected when the plugin is created") {
  CHECK_THROWS_AS(make_gmr({{"covariance", "calinon"}}), inklearn::ConfigError);
  CHECK_THROWS_AS(make_gmr({{"reg", -1.0}}), inklearn::ConfigError);
  CHECK_THROWS_AS(make_gmr({{"regularisation", 1.0}}), inklearn::ConfigError);
}
