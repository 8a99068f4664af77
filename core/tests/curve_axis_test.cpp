#include <catch2/catch.hpp>

#include <cmath>

#include "inklearn/core/curve_axis.hpp"
#include "inklearn/core/rng.hpp"

namespace curve = inklearn::curve;

namespace {
// Brute force: the global minimum of the distance to y = c x^2 + b by dense search + refinement.
double brute_min_distance(double c, double b, double y1, double y2) {
  auto d2 = [&](double z) { return (z - y1) * (z - y1) + (c * z * z + b - y2) * (c * z * z + b - y2); };
  const double span = std::abs(y1) + std::abs(y2 - b) + 1.0;
  double best_z = 0, best = d2(0);
  const int n = 20000;
  for (int i = 0; i <= n; ++i) {
    const double z = -span + 2.0 * span * i / n;
    if (d2(z) < best) {
      best = d2(z);
      best_z = z;
    }
  }
  double lo = best_z - 2.0 * span / n, hi = best_z + 2.0 * span / n;  // golden section
  for (int it = 0; it < 200; ++it) {
    const double m1 = lo + (hi - lo) * 0.381966, m2 = hi - (hi - lo) * 0.381966;
    if (d2(m1) < d2(m2))
      hi = m2;
    else
      lo = m1;
  }
  return std::sqrt(d2(0.5 * (lo + hi)));
}
}  // namespace

TEST_CASE("projection agrees with a brute-force search on 10000 random cases") {
  inklearn::Rng rng(7);
  int worst_case = -1;
  double worst = 0;
  for (int i = 0; i < 10000; ++i) {
    const double scale = std::pow(10.0, -6.0 + 6.5 * rng.uniform());  // |c| from 1e-6 to ~3
    double c = (rng.uniform() < 0.5 ? -1 : 1) * scale;
    if (i % 50 == 0) c = 0.0;
    const double b = 20 * rng.uniform() - 10;
    double y1 = 40 * rng.uniform() - 20, y2 = 40 * rng.uniform() - 20;
    if (i % 7 == 0 && c != 0.0) {  // near the focus (0, b + 1/(4c)) and the evolute
      y1 = 1e-3 * (rng.uniform() - 0.5);
      y2 = b + 1.0 / (4.0 * c) + 1e-3 * (rng.uniform() - 0.5);
    }
    const auto p = curve::project(c, b, y1, y2, curve::ProjectionRule::kNearest);
    REQUIRE(p.count == 1);
    const double brute = brute_min_distance(c, b, y1, y2);
    const double err = std::abs(p.distance[0] - brute);
    if (err > worst) {
      worst = err;
      worst_case = i;
    }
    // The foot is a stationary point of the distance: the residual must be tiny.
    const double z = p.z[0];
    const double stationarity = (z - y1) + 2 * c * z * (c * z * z + b - y2);
    CHECK(std::abs(stationarity) < 1e-8 * (1 + std::abs(y1) + std::abs(y2)));
  }
  INFO("worst case " << worst_case);
  CHECK(worst < 1e-9);
}

TEST_CASE("minima rule keeps the two outer roots when three are real") {
  // Point on the axis of symmetry, inside the parabola beyond the focus: two symmetric feet.
  const auto p = curve::project(0.5, 0.0, 0.0, 5.0);
  REQUIRE(p.count == 2);
  CHECK(p.z[0] == Approx(-p.z[1]));
  CHECK(p.distance[0] == Approx(p.distance[1]));
  const auto all = curve::project(0.5, 0.0, 0.0, 5.0, curve::ProjectionRule::kAllRoots);
  CHECK(all.count == 3);
}

TEST_CASE("arc length matches numerical quadrature and inverts") {
  for (double c : {0.0, 1e-7, 1e-3, 0.05, 2.0, -0.7}) {
    for (double z : {-30.0, -1.0, 1e-5, 0.3, 12.0}) {
      const int n = 20000;
      double s = 0;
      for (int i = 0; i < n; ++i) {
        const double x = z * (i + 0.5) / n;
        s += std::sqrt(1 + 4 * c * c * x * x) * z / n;
      }
      CHECK(curve::arc_length(c, z) == Approx(s).epsilon(1e-7).margin(1e-12));
      CHECK(curve::abscissa_at_arc_length(c, curve::arc_length(c, z)) == Approx(z).epsilon(1e-12).margin(1e-12));
    }
  }
}
