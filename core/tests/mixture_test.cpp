#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/LU>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/mixture.hpp"

using inklearn::Mixture;

TEST_CASE("a single linear component has the closed-form Gaussian log-density") {
  Eigen::Vector2d mu(1, 2);
  Eigen::Matrix2d S;
  S << 4, 1, 1, 2;
  Mixture m(2, {Mixture::linear_component(1.0, mu, S)});
  m.validate();
  Eigen::MatrixXd X(1, 2);
  X << 3, 1;
  const Eigen::Vector2d d = X.row(0).transpose() - mu;
  const double expected = -std::log(2 * M_PI) - 0.5 * std::log(S.determinant()) - 0.5 * d.dot(S.inverse() * d);
  CHECK(m.log_likelihood(X) == Approx(expected).epsilon(1e-12));
  CHECK(m.free_parameters() == 5);
}

TEST_CASE("a curved component with c = 0 equals the Gaussian it degenerates to") {
  Eigen::Matrix2d Q;
  const double a = 0.4;
  Q << std::cos(a), std::sin(a), -std::sin(a), std::cos(a);
  inklearn::Component k;
  k.weight = 1;
  k.type = inklearn::AxisType::kCurved;
  k.translation = Eigen::Vector2d(3, -1);
  k.rotation = Q;
  k.curvature = 0;
  k.offset = 0.5;
  k.sigma1 = 9;
  k.sigma2 = 0.7;
  k.mean = k.translation + Q.transpose() * Eigen::Vector2d(0, k.offset);
  k.covariance = Q.transpose() * Eigen::Vector2d(k.sigma1, k.sigma2).asDiagonal() * Q;
  Mixture curved(2, {k});
  Mixture gauss(2, {Mixture::linear_component(1.0, k.mean, k.covariance)});
  Eigen::MatrixXd X(3, 2);
  X << 0, 0, 4, 2, -3, 5;
  CHECK(curved.log_density(X).isApprox(gauss.log_density(X), 1e-10));
  const auto ac = curved.axis_coordinates(X);
  const auto ag = gauss.axis_coordinates(X);
  CHECK(ac.l2.isApprox(ag.l2, 1e-10));
  CHECK(ac.l1.cwiseAbs().isApprox(ag.l1.cwiseAbs(), 1e-10));
}

TEST_CASE("responsibilities sum to one and JSON round-trips") {
  Mixture m(2, {Mixture::linear_component(0.3, Eigen::Vector2d(0, 0), Eigen::Matrix2d::Identity()),
                Mixture::linear_component(0.7, Eigen::Vector2d(5, 0), 2 * Eigen::Matrix2d::Identity())});
  Eigen::MatrixXd X = Eigen::MatrixXd::Random(50, 2) * 4;
  const Eigen::MatrixXd r = m.responsibilities(X);
  CHECK((r.rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-12);
  const Mixture back = Mixture::from_json(m.to_json());
  CHECK(back.log_likelihood(X) == Approx(m.log_likelihood(X)).epsilon(1e-14));
}

TEST_CASE("validate names the broken invariant") {
  Mixture bad(2, {Mixture::linear_component(0.5, Eigen::Vector2d(0, 0), Eigen::Matrix2d::Identity())});
  CHECK_THROWS_WITH(bad.validate(), Catch::Matchers::Contains("sum to"));
  auto k = Mixture::linear_component(1.0, Eigen::Vector2d(0, 0), Eigen::Matrix2d::Identity());
  k.mean[0] = std::nan("");
  CHECK_THROWS_WITH(Mixture(2, {k}).validate(), Catch::Matchers::Contains("non-finite"));
  CHECK_THROWS_AS(Mixture::from_json({{"format", "x"}}), inklearn::DataError);
}

TEST_CASE("a mixture or component of 0 dimensions, and a covariance of the wrong size, are DataErrors") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(Mixture(0, {}), Contains("0 dimensions"));
  CHECK_THROWS_AS(Mixture(-1, {}), inklearn::DataError);
  CHECK_THROWS_WITH(Mixture::linear_component(1.0, Eigen::VectorXd(0), Eigen::MatrixXd(0, 0)),
                    Contains("at least 1 dimension"));
  CHECK_THROWS_WITH(Mixture::linear_component(1.0, Eigen::Vector2d(0, 0), Eigen::Matrix3d::Identity()),
                    Contains("needs a 2 x 2 covariance, got 3 x 3"));
  CHECK_NOTHROW(
      Mixture(1, {Mixture::linear_component(1.0, Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Identity(1, 1))}));
}
