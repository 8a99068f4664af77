// simd::log_positive against std::log (glibc's, correctly rounded in all but rare cases): the
// distance in units in the last place over the range its users need and far beyond it.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>

#include "inklearn/simd/log.hpp"

namespace {

using inklearn::simd::log_positive;

/// Units in the last place between two finite doubles of the same sign.
std::int64_t ulps(double a, double b) {
  const auto ia = std::bit_cast<std::int64_t>(a), ib = std::bit_cast<std::int64_t>(b);
  return ia > ib ? ia - ib : ib - ia;
}

}  // namespace

TEST_CASE("log_positive is within 2 ulp of std::log on positive normal numbers", "[simd][log]") {
  std::int64_t worst = 0;
  double worst_at = 0.0;
  long exact = 0, total = 0, bad = 0;
  const auto check = [&](double x) {
    const double got = log_positive(x), want = std::log(x);
    if (!std::isfinite(got) || (want != 0.0 && std::signbit(got) != std::signbit(want))) {
      ++bad;
      return;
    }
    const std::int64_t u = want == 0.0 ? (got == 0.0 ? 0 : 1 << 30) : ulps(got, want);
    if (u > worst) worst = u, worst_at = x;
    exact += u == 0;
    ++total;
  };
  // The E-step's sums lie in [1, K]: densely there, including just around 1 (where log is tiny
  // and every relative error shows), then log-spaced over the whole normal range.
  for (int i = 0; i <= 300000; ++i) check(1.0 + 99.0 * i / 300000.0 + 1.1e-9 * (i % 7));
  for (int i = 1; i <= 20000; ++i) check(1.0 + i * 1e-12), check(1.0 - i * 1e-13);
  for (int i = 0; i <= 200000; ++i) check(std::exp(-707.0 + 1414.0 * i / 200000.0));
  for (int e = -1021; e <= 1023; ++e)  // both sides of every power of 2 and of its sqrt(2) multiple
    for (double f : {1.0, 1.0000000000000002, 0.9999999999999999, 1.4142135623730951, 1.414213562373095})
      check(std::ldexp(f, e));
  INFO("worst " << worst << " ulp at x = " << worst_at << "; exact in " << exact << " of " << total);
  CHECK(bad == 0);
  CHECK(worst <= 2);
  CHECK(exact > total * 9 / 10);  // most values are glibc's to the bit (about 96 %)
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
