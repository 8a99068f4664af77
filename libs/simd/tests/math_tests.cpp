// simd::exp_nonpositive and simd::log_positive against std::exp and std::log (glibc's, correctly
// rounded in all but rare cases): the distance in units in the last place over the ranges their
// users need and beyond, and their special values.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "inklearn/simd/exp.hpp"
#include "inklearn/simd/log.hpp"

namespace {

using inklearn::simd::exp_nonpositive;
using inklearn::simd::log_positive;

/// The distances in units in the last place between a function and its reference: the worst,
/// where, how many values are equal to the bit, and how many are not finite or have the wrong
/// sign (`bad`).
struct UlpTally {
  std::int64_t worst = 0;
  double worst_at = 0.0;
  long exact = 0, total = 0, bad = 0;

  void add(double x, double got, double want) {
    if (!std::isfinite(got) || std::signbit(got) != std::signbit(want)) {
      ++bad;
      return;
    }
    const auto ig = std::bit_cast<std::int64_t>(got), iw = std::bit_cast<std::int64_t>(want);
    const std::int64_t u = ig > iw ? ig - iw : iw - ig;  // same sign: the bit patterns order like the values
    if (u > worst) worst = u, worst_at = x;
    exact += u == 0;
    ++total;
  }
};

}  // namespace

TEST_CASE("exp_nonpositive is within 1 ulp of std::exp on [-708, 0]", "[simd][exp]") {
  UlpTally t;
  const auto check = [&t](double x) { t.add(x, exp_nonpositive(x), std::exp(x)); };
  // A dense sweep near 0 (the E-steps' exponents are mostly there) and a coarse one to -708,
  // offset so that the points are not multiples of ln 2 / 2 (the reduction's boundaries are
  // checked on their own below).
  for (int i = 0; i <= 200000; ++i) check(-40.0 * i / 200000.0 - 1.234567e-7 * (i % 7));
  for (int i = 0; i <= 100000; ++i) check(-708.0 * i / 100000.0 + 3.3e-9 * (i % 5));
  for (int n = 1; n < 2040; ++n)  // both sides of every boundary n ln 2 / 2 of the reduction
    for (double d : {-1e-13, 0.0, 1e-13}) {
      const double x = -0.5 * n * 0.69314718055994530942 + d;
      if (x >= -708.0 && x <= 0.0) check(x);
    }
  for (double x : {-1e-300, -4.9e-324, -1e-17, -1e-9, -0.5, -1.0, -700.0, -707.999}) check(x);
  INFO("worst " << t.worst << " ulp at x = " << t.worst_at << "; exact in " << t.exact << " of " << t.total);
  CHECK(t.bad == 0);
  CHECK(t.worst <= 1);
  CHECK(t.exact > t.total * 4 / 5);  // most values are glibc's to the bit (about 90 %)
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

TEST_CASE("log_positive is within 2 ulp of std::log on positive normal numbers", "[simd][log]") {
  UlpTally t;
  const auto check = [&t](double x) {
    if (x == 1.0) return;  // log 1 = 0 is checked exactly below (0 has no ulp scale)
    t.add(x, log_positive(x), std::log(x));
  };
  // The E-step's sums lie in [1, K]: densely there, including just around 1 (where log is tiny
  // and every relative error shows), then log-spaced over the whole normal range.
  for (int i = 0; i <= 300000; ++i) check(1.0 + 99.0 * i / 300000.0 + 1.1e-9 * (i % 7));
  for (int i = 1; i <= 20000; ++i) check(1.0 + i * 1e-12), check(1.0 - i * 1e-13);
  for (int i = 0; i <= 200000; ++i) check(std::exp(-707.0 + 1414.0 * i / 200000.0));
  for (int e = -1021; e <= 1023; ++e)  // both sides of every power of 2 and of its sqrt(2) multiple
    for (double f : {1.0, 1.0000000000000002, 0.9999999999999999, 1.4142135623730951, 1.414213562373095})
      check(std::ldexp(f, e));
  INFO("worst " << t.worst << " ulp at x = " << t.worst_at << "; exact in " << t.exact << " of " << t.total);
  CHECK(t.bad == 0);
  CHECK(t.worst <= 2);
  CHECK(t.exact > t.total * 9 / 10);  // most values are glibc's to the bit (about 96 %)
}

TEST_CASE("log_positive's known values", "[simd][log]") {
  CHECK(log_positive(1.0) == 0.0);  // the best term alone: log p(x_n) is that term, exactly
  CHECK(log_positive(2.0) == Approx(0.69314718055994531).epsilon(1e-16));
  CHECK(log_positive(0.5) == Approx(-0.69314718055994531).epsilon(1e-16));
  CHECK(log_positive(10.0) == Approx(2.302585092994046).epsilon(1e-16));
  CHECK(log_positive(1e300) == Approx(690.77552789821368).epsilon(1e-16));
  CHECK(log_positive(1e-300) == Approx(-690.77552789821368).epsilon(1e-16));
  CHECK(log_positive(3.0) + log_positive(7.0) == Approx(log_positive(21.0)).epsilon(1e-15));
}
