// Known answers of the stroke measures: a straight line turns 0, a circle 2 pi per 2 pi r, a
// reversed stroke runs the other way, DTW and Frechet of polylines worked out by hand.
#include <cmath>
#include <cstdlib>
#include <limits>

#include <catch2/catch.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/stroke_measures/stroke_measures.hpp"

using namespace inklearn::stroke_measures;
using Catch::Detail::Approx;

namespace {

Polyline line(std::initializer_list<std::pair<double, double>> pts) {
  Polyline p(static_cast<Eigen::Index>(pts.size()), 2);
  Eigen::Index i = 0;
  for (const auto& [x, y] : pts) p.row(i++) << x, y;
  return p;
}

Polyline circle(double r, int n, double turns = 1.0) {
  Polyline p(n + 1, 2);
  for (int i = 0; i <= n; ++i) {
    const double a = turns * 2.0 * M_PI * i / n;
    p.row(i) << 100.0 + r * std::cos(a), 50.0 + r * std::sin(a);
  }
  return p;
}

}  // namespace

TEST_CASE("resample keeps the ends and spaces points equally") {
  const Polyline p = line({{0, 0}, {10, 0}, {10, 5}});
  const Polyline r = resample(p, 1.0);
  REQUIRE(r.rows() == 16);
  CHECK(r(0, 0) == 0.0);
  CHECK(r(15, 0) == 10.0);
  CHECK(r(15, 1) == 5.0);
  for (Eigen::Index i = 1; i < r.rows(); ++i) CHECK((r.row(i) - r.row(i - 1)).norm() <= 1.0 + 1e-9);
  CHECK(r(12, 0) == Approx(10.0));
  CHECK(r(12, 1) == Approx(2.0));
  CHECK(length(r) == Approx(15.0));
  const Polyline dot = resample(line({{3, 4}}), 1.0);
  REQUIRE(dot.rows() == 2);
  CHECK(dot(1, 0) == 3.0);
  CHECK_THROWS_AS(resample(Polyline(0, 2), 1.0), inklearn::DataError);
  CHECK_THROWS_AS(resample(p, 0.0), inklearn::DataError);
}

TEST_CASE("a straight line turns 0, a circle 2 pi per turn, a right angle pi/2") {
  CHECK(turning_per_100px(line({{0, 0}, {30, 40}, {60, 80}})) == Approx(0.0).margin(1e-9));
  CHECK(total_turning(line({{0, 0}, {10, 0}, {10, 10}})) == Approx(M_PI / 2));
  CHECK(total_turning(line({{0, 0}, {10, 0}, {10, 0}, {0, 0}})) == Approx(M_PI));  // a repeated point is skipped
  // Chords of a circle miss half a chord's angle at each end: 0.5 px / r, well under 1 %.
  for (double r : {20.0, 50.0}) {
    const Polyline c = circle(r, 4000);
    CHECK(total_turning(resample(c, 0.5)) == Approx(2.0 * M_PI).epsilon(0.01));
    CHECK(turning_per_100px(c, 0.5) == Approx(100.0 / r).epsilon(0.01));  // 2 pi per 2 pi r
    CHECK(turning_per_100px(circle(r, 4000, 0.5), 0.5) == Approx(100.0 / r).epsilon(0.01));
  }
  CHECK(turning_per_100px(circle(50.0, 4000, 0.5), 2.0) == Approx(2.0).epsilon(0.02));
  // A zigzag of amplitude 1 px is seen at 1 px spacing, not at 20 px.
  Polyline zig(101, 2);
  for (int i = 0; i <= 100; ++i) zig.row(i) << i, (i % 2) * 1.0;
  CHECK(total_turning(zig) / length(zig) * 100.0 == Approx(99 * M_PI / 2 / (100 * std::sqrt(2.0)) * 100.0));
  CHECK(turning_per_100px(zig, 1.0) > 50.0);
  CHECK(turning_per_100px(zig, 20.0) < 10.0);
  CHECK(turning_per_100px(line({{0, 0}, {1, 0}}), 2.0) == 0.0);  // shorter than the spacing
}

TEST_CASE("a reversed stroke runs the other way") {
  const Polyline hook = line({{10, 10}, {10, 80}, {0, 70}});
  CHECK(same_direction(hook, hook));
  CHECK_FALSE(same_direction(reversed(hook), hook));
  CHECK_FALSE(same_direction(hook, reversed(hook)));
  // Shifted and slightly bent, the same way.
  CHECK(same_direction(line({{13, 12}, {11, 50}, {12, 78}, {3, 72}}), hook));
  CHECK(reversed(hook)(0, 1) == 70.0);
}

TEST_CASE("DTW and discrete Frechet of known polylines") {
  // Parallel segments 3 apart, sampled alike: every pair is 3 apart.
  const Polyline a = line({{0, 0}, {1, 0}, {2, 0}, {3, 0}});
  const Polyline b = line({{0, 3}, {1, 3}, {2, 3}, {3, 3}});
  CHECK(dtw_mean(a, b) == Approx(3.0));
  CHECK(discrete_frechet(a, b) == Approx(3.0));
  CHECK(hausdorff(a, b) == Approx(3.0));
  CHECK(dtw_mean(a, a) == 0.0);
  // A detour of 4 at one point: Frechet sees the worst pair, DTW the mean over the path.
  const Polyline c = line({{0, 0}, {1, 0}, {2, 4}, {3, 0}});
  CHECK(discrete_frechet(a, c) == Approx(std::sqrt(16.0)));
  CHECK(dtw_mean(a, c) == Approx(4.0 / 4.0));
  // Reversed: Frechet must couple the start with the far end.
  CHECK(discrete_frechet(a, reversed(a)) == Approx(3.0));
  CHECK(hausdorff(a, reversed(a)) == 0.0);
  // Different sampling: {0,0},{3,0} against a: DTW path (0,0),(0,1),(1,2),(1,3)... mean = (0+1+1+0)/4.
  CHECK(dtw_mean(line({{0, 0}, {3, 0}}), a) == Approx(0.5));
  CHECK(discrete_frechet(line({{0, 0}, {3, 0}}), a) == Approx(1.0));
  CHECK_THROWS_AS(dtw_mean(Polyline(0, 2), a), inklearn::DataError);
}

TEST_CASE("DTW and Frechet equal the full cost matrix's recurrences to the bit") {
  // The textbook recurrences over the whole n x m matrix: DTW with ties to the fewest steps (the
  // diagonal first, then the row above, then the left cell), Frechet as max(min of the three
  // predecessors, distance); against the library's anti-diagonals.
  const auto full = [](const Polyline& a, const Polyline& b, bool frechet) {
    const Eigen::Index n = a.rows(), m = b.rows();
    Eigen::MatrixXd cost(n, m);
    Eigen::MatrixXi steps(n, m);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < m; ++j) {
        const double d = (a.row(i) - b.row(j)).norm();
        if (i == 0 && j == 0) {
          cost(i, j) = d, steps(i, j) = 1;
          continue;
        }
        double best = std::numeric_limits<double>::infinity();
        int s = 0;
        const auto consider = [&](double c, int k) {
          if (c < best || (c == best && k < s)) best = c, s = k;
        };
        if (i > 0 && j > 0) consider(cost(i - 1, j - 1), steps(i - 1, j - 1));
        if (i > 0) consider(cost(i - 1, j), steps(i - 1, j));
        if (j > 0) consider(cost(i, j - 1), steps(i, j - 1));
        cost(i, j) = frechet ? std::max(best, d) : best + d, steps(i, j) = s + 1;
      }
    return frechet ? cost(n - 1, m - 1) : cost(n - 1, m - 1) / steps(n - 1, m - 1);
  };
  std::srand(7);
  const auto check = [&](const Polyline& a, const Polyline& b) {
    CHECK(dtw_mean(a, b) == full(a, b, false));
    CHECK(dtw_mean(b, a) == full(b, a, false));
    CHECK(discrete_frechet(a, b) == full(a, b, true));
    CHECK(discrete_frechet(b, a) == full(b, a, true));
  };
  for (int n = 1; n <= 13; ++n)
    for (int m = 1; m <= 9; ++m) {
      CAPTURE(n, m);
      // Integer coordinates make exact ties between paths common.
      Polyline a(n, 2), b(m, 2);
      for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = std::rand() % 4;
      for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = std::rand() % 4;
      check(a, b);
    }
  // Longer polylines with fractional coordinates (every clone's vector loop and its tail), in 2-D,
  // 1-D and 3-D.
  for (const int dims : {2, 1, 3})
    for (const auto& [n, m] : {std::pair{37, 61}, std::pair{100, 3}, std::pair{1, 50}, std::pair{64, 64}}) {
      CAPTURE(dims, n, m);
      Polyline a(n, dims), b(m, dims);
      for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = (std::rand() % 1000) / 7.0;
      for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = (std::rand() % 1000) / 7.0;
      check(a, b);
    }
}

TEST_CASE("assignment finds the cheapest one-to-one matching") {
  Eigen::MatrixXd c(3, 3);
  c << 4, 1, 3, 2, 0, 5, 3, 2, 2;
  CHECK(assign(c) == std::vector<int>{1, 0, 2});  // 1 + 2 + 2 = 5
  Eigen::MatrixXd wide(2, 3);
  wide << 5, 1, 9, 1, 2, 9;
  CHECK(assign(wide) == std::vector<int>{1, 0});
  Eigen::MatrixXd tall = wide.transpose();  // 3 rows, 2 columns: the row of 9s is left out
  CHECK(assign(tall) == std::vector<int>{1, 0, -1});
  CHECK(assign(Eigen::MatrixXd(0, 2)).empty());
}

TEST_CASE("box map fits one box onto another") {
  const Eigen::AlignedBox2d from(Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 20));
  const Eigen::AlignedBox2d to(Eigen::Vector2d(5, 5), Eigen::Vector2d(25, 15));
  const BoxMap m = BoxMap::fit(from, to);
  const Polyline p = m.apply(line({{0, 0}, {10, 20}}));
  CHECK(p(0, 0) == Approx(5.0));
  CHECK(p(0, 1) == Approx(5.0));
  CHECK(p(1, 0) == Approx(25.0));
  CHECK(p(1, 1) == Approx(15.0));
  const Eigen::AlignedBox2d b = bounds({line({{1, 2}, {3, -1}}), line({{0, 5}})});
  CHECK(b.min().x() == 0.0);
  CHECK(b.max().y() == 5.0);
}
