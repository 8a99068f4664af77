// Coherent point drift: a known affine map and a known smooth warp are recovered.
#include <catch2/catch.hpp>

#include <cmath>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/rng.hpp"
#include "inklearn/registration/cpd.hpp"

using namespace inklearn::registration;

namespace {

// Points on an open "S" curve and a cross: a shape without symmetries.
Points shape(int n) {
  Points p(2 * n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1);
    p.row(i) << t, 0.3 * std::sin(6.0 * t);
    p.row(n + i) << 0.2 + 0.1 * t, 0.6 * t - 0.2;
  }
  return p;
}

// Mean distance from each row of `a` to the nearest row of `b` (CPD may slide points along a
// curve: that is no error).
double mean_nearest(const Points& a, const Points& b) {
  double sum = 0;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    sum += std::sqrt((b.rowwise() - a.row(i)).rowwise().squaredNorm().minCoeff());
  return sum / static_cast<double>(a.rows());
}

}  // namespace

TEST_CASE("affine CPD recovers a known affine map with noise and outliers") {
  const Points y = shape(60);
  AffineMap truth;
  truth.a << 1.1, 0.15, -0.1, 0.9;
  truth.t << 0.05, -0.08;
  Points x = truth.apply(y);
  inklearn::Rng rng(3);
  for (Eigen::Index i = 0; i < x.rows(); ++i) x.row(i) += 0.003 * Eigen::RowVector2d(rng.normal(), rng.normal());
  x.conservativeResize(x.rows() + 10, 2);
  for (Eigen::Index i = x.rows() - 10; i < x.rows(); ++i) x.row(i) << rng.uniform(), rng.uniform();
  const AffineResult r = affine_cpd(x, y, {0.1, 100, 1e-6, 1e-10});
  CHECK((r.map.a - truth.a).norm() < 0.02);
  CHECK((r.map.t - truth.t).norm() < 0.01);
  CHECK(r.iterations > 1);
}

TEST_CASE("non-rigid CPD follows a smooth warp that affine CPD cannot") {
  const Points y = shape(60);
  Points x = y;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    x(i, 1) += 0.08 * std::sin(3.0 * y(i, 0));
    x(i, 0) += 0.05 * std::cos(4.0 * y(i, 1));
  }
  const AffineResult a = affine_cpd(x, y, {0.0, 100, 1e-6, 1e-10});
  const Points ya = a.map.apply(y);
  NonrigidOptions o;
  // Run to convergence (246 iterations here): stopped at a fixed iteration count, the result would
  // depend on rounding (it moved by 0.4 % between an -O2 and an -O1 sanitizer build).
  o.cpd = {0.0, 1000, 1e-6, 1e-10};
  o.beta = 0.2;
  o.lambda = 0.5;
  const NonrigidResult n = nonrigid_cpd(x, ya, farthest_points(ya, 30), o, a.sigma2);
  REQUIRE(n.iterations < 1000);
  const double affine_error = mean_nearest(ya, x);
  const double nonrigid_error = mean_nearest(n.field.apply(ya), x);
  INFO("mean distance to the warped set: affine " << affine_error << ", non-rigid " << nonrigid_error);
  // The point spacing is ~0.035; affine CPD leaves 0.0117 of the warp, the smooth field (lambda
  // 0.5 keeps it from interpolating exactly) 0.0034.
  CHECK(nonrigid_error < 0.005);
  CHECK(nonrigid_error < 0.4 * affine_error);
}

TEST_CASE("CPD rejects empty sets and bad options") {
  const Points y = shape(10);
  CHECK_THROWS_AS(affine_cpd(Points(0, 2), y, {}), inklearn::DataError);
  CHECK_THROWS_AS(affine_cpd(y, y, {1.0, 10, 1e-3, 1e-8}), inklearn::DataError);
  NonrigidOptions o;
  o.beta = 0;
  CHECK_THROWS_AS(nonrigid_cpd(y, y, y, o), inklearn::DataError);
}

TEST_CASE("farthest_points spreads its picks") {
  const Points y = shape(50);
  const Points f = farthest_points(y, 8);
  REQUIRE(f.rows() == 8);
  double closest = 1e9;
  for (int i = 0; i < 8; ++i)
    for (int j = i + 1; j < 8; ++j) closest = std::min(closest, (f.row(i) - f.row(j)).norm());
  CHECK(closest > 0.1);
  CHECK(farthest_points(y, 500).rows() == y.rows());
}
