// simd::exp_nonpositive against std::exp (glibc's, correctly rounded in all but rare cases): the
// distance in units in the last place over the whole range it serves, and its special values.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "inklearn/simd/exp.hpp"

namespace {

using inklearn::simd::exp_nonpositive;

/// Units in the last place between two positive finite doubles.
std::int64_t ulps(double a, double b) {
  const auto ia = std::bit_cast<std::int64_t>(a), ib = std::bit_cast<std::int64_t>(b);
  return ia > ib ? ia - ib : ib - ia;
}

}  // namespace

TEST_CASE("exp_nonpositive is within 1 ulp of std::exp on [-708, 0]", "[simd][exp]") {
  std::int64_t worst = 0;
  double worst_at = 0.0;
  long exact = 0, total = 0, bad = 0;
  // A dense sweep near 0 (the E-steps' exponents are mostly there) and a coarse one to -708,
  // offset so that the points are not multiples of ln 2 / 2 (the reduction's boundaries are
  // checked on their own below).
  const auto check = [&](double x) {
    const double got = exp_nonpositive(x), want = std::exp(x);
    if (!(std::isfinite(got) && got > 0.0)) {
      ++bad;
      return;
    }
    const std::int64_t u = ulps(got, want);
    if (u > worst) worst = u, worst_at = x;
    exact += u == 0;
    ++total;
  };
  for (int i = 0; i <= 200000; ++i) check(-40.0 * i / 200000.0 - 1.234567e-7 * (i % 7));
  for (int i = 0; i <= 100000; ++i) check(-708.0 * i / 100000.0 + 3.3e-9 * (i % 5));
  for (int n = 1; n < 2040; ++n)  // both sides of every boundary n ln 2 / 2 of the reduction
    for (double d : {-1e-13, 0.0, 1e-13}) {
      const double x = -0.5 * n * 0.69314718055994530942 + d;
      if (x >= -708.0 && x <= 0.0) check(x);
    }
  for (double x : {-1e-300, -4.9e-324, -1e-17, -1e-9, -0.5, -1.0, -700.0, -707.999}) check(x);
  INFO("worst " << worst << " ulp at x = " << worst_at << "; exact in " << exact << " of " << total);
  CHECK(bad == 0);
  CHECK(worst <= 1);
  CHECK(exact > total * 4 / 5);  // most values are glibc's to the bit (about 90 %)
}

TEST_CASE("exp_nonpositive's special values", "[simd][exp]") {
  CHECK(exp_nonpositive(0.0) == 1.0);  // the best term of a log-sum-exp weighs exactly 1
  CHECK(exp_nonpositive(-0.0) == 1.0);
  CHECK(exp_nonpositive(-708.5) == 0.0);  // below the normal range: 0, not a subnormal or garbage
  CHECK(exp_nonpositive(-1e6) == 0.0);
  CHECK(exp_nonpositive(-std::numeric_limits<double>::infinity()) == 0.0);  // a pruned term
  CHECK(std::isnan(exp_nonpositive(std::numeric_limits<double>::quiet_NaN())));
  // exp(a + b) = exp(a) exp(b) to within rounding across the reduction's steps.
  CHECK(exp_nonpositive(-10.0) * exp_nonpositive(-20.0) == Approx(exp_nonpositive(-30.0)).epsilon(1e-15));
  CHECK(exp_nonpositive(-1.0) == Approx(0.36787944117144233).epsilon(1e-16));
}
