#include <catch2/catch.hpp>

#include <cmath>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/trajectory_metrics.hpp"

using namespace inklearn::host;

TEST_CASE("rmse of a constant offset is the offset's length") {
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(50, 2);
  Eigen::MatrixXd b = a.rowwise() + Eigen::RowVector2d(3.0, 4.0);
  CHECK(rmse(a, b) == Approx(5.0));
  CHECK(rmse(a, a) == 0.0);
  // Two points, errors 1 and 3: sqrt((1 + 9) / 2).
  Eigen::MatrixXd c(2, 1), d(2, 1);
  c << 0, 0;
  d << 1, 3;
  CHECK(rmse(c, d) == Approx(std::sqrt(5.0)));
  CHECK_THROWS_AS(rmse(a, a.topRows(10)), inklearn::DataError);
}

TEST_CASE("dtw: zero for a re-timed copy, exact on small cases") {
  Eigen::MatrixXd a(3, 1), slow(5, 1);
  a << 0, 1, 2;
  slow << 0, 0, 1, 2, 2;  // same path, samples repeated
  const DtwResult same = dtw(a, slow);
  CHECK(same.distance == 0.0);
  CHECK(same.path_length == 5);
  // a = (0, 1, 2) against (1, 2, 3): the diagonal costs 3; the best path pairs (0,1) (1,1) (2,2)
  // (2,3) for 1 + 0 + 0 + 1 = 2.
  const DtwResult shifted = dtw(a, (a.array() + 1.0).matrix());
  CHECK(shifted.distance == Approx(2.0));
  CHECK(shifted.path_length == 4);
  CHECK(shifted.mean_cost == Approx(shifted.distance / shifted.path_length));
  // Single points: the Euclidean distance.
  Eigen::MatrixXd p(1, 2), q(1, 2);
  p << 0, 0;
  q << 3, 4;
  CHECK(dtw(p, q).distance == Approx(5.0));
  CHECK(dtw(p, q).path_length == 1);
  CHECK_THROWS_AS(dtw(p, Eigen::MatrixXd(0, 2)), inklearn::DataError);
}

TEST_CASE("interpolate: linear inside, held outside") {
  Eigen::VectorXd t(3);
  t << 0, 1, 3;
  Eigen::MatrixXd v(3, 2);
  v << 0, 0, 10, 1, 30, 5;
  Eigen::VectorXd at(5);
  at << -1, 0.5, 1, 2, 4;
  const Eigen::MatrixXd r = interpolate(t, v, at);
  CHECK(r(0, 0) == 0.0);
  CHECK(r(1, 0) == Approx(5.0));
  CHECK(r(2, 1) == Approx(1.0));
  CHECK(r(3, 0) == Approx(20.0));
  CHECK(r(3, 1) == Approx(3.0));
  CHECK(r(4, 1) == 5.0);
  Eigen::VectorXd bad(3);
  bad << 0, 2, 1;
  CHECK_THROWS_AS(interpolate(bad, v, at), inklearn::DataError);
}

TEST_CASE("tube fraction counts Mahalanobis distances up to n sigma") {
  // Covariance diag(4, 1): sigma 2 along x, 1 along y.
  Eigen::MatrixXd cov(2, 2);
  cov << 4, 0, 0, 1;
  Eigen::MatrixXd means = Eigen::MatrixXd::Zero(4, 2), pts(4, 2);
  pts << 5.9, 0,  // 2.95 sigma: inside
      0, 3.0,     // exactly 3 sigma: inside
      0, 3.1,     // outside
      4.8, 2.0;   // sqrt(2.4^2 + 2^2) = 3.12 sigma: outside
  const std::vector<Eigen::MatrixXd> covs(4, cov);
  CHECK(tube_fraction(pts, means, covs, 3.0) == Approx(0.5));
  CHECK(tube_fraction(pts, means, covs, 10.0) == 1.0);
  std::vector<Eigen::MatrixXd> singular(4, Eigen::MatrixXd::Zero(2, 2));
  CHECK_THROWS_AS(tube_fraction(pts, means, singular, 3.0), inklearn::DataError);
}
