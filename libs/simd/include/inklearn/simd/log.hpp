#pragma once
/// \file log.hpp
/// log_positive: the natural logarithm of a positive normal double in plain arithmetic that GCC
/// vectorises inside a cloned loop (clones.hpp), where a call to std::log would stay one scalar call
/// per value. Used by curved-em's E-step for log p(x_n) of every sample. Compile its users with
/// -ffp-contract=off when a result must not depend on the CPU.
#include <bit>
#include <cstdint>

namespace inklearn::simd {

/// log(x) for a positive normal x: x = 2^k m with m in [sqrt(1/2), sqrt(2)) (read from the bits),
/// log m = 2 atanh(f) with f = (m - 1) / (m + 1), |f| <= 0.1716, by its series to f^23
/// (truncation below 1e-17 relative), plus k ln 2 in two parts (Cody-Waite). Within 2 units in the
/// last place of std::log, and equal to it for about 96 % of arguments (tests/math_tests.cpp);
/// log(1) is exactly 0. Zero, negative, subnormal,
/// infinite and NaN arguments give unspecified values: the caller keeps them out.
[[gnu::always_inline]] inline double log_positive(double x) {
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 0x3FE62E42FEE00000: k kLn2Hi is exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr std::int64_t kSqrtHalf = 0x3FE6A09E667F3BCD;     // the bits of sqrt(1/2)
  constexpr std::int64_t kShifterBits = 0x4338000000000000;  // the bits of 1.5 2^52
  constexpr double kShifter = 6755399441055744.0;
  const std::int64_t bits = std::bit_cast<std::int64_t>(x);
  const std::int64_t k = (bits - kSqrtHalf) >> 52;  // m = x / 2^k lands in [sqrt(1/2), sqrt(2))
  const double m = std::bit_cast<double>(bits - k * (std::int64_t{1} << 52));
  const double dk = std::bit_cast<double>(kShifterBits + k) - kShifter;  // k as a double, exactly
  const double f = (m - 1.0) / (m + 1.0);                                // m - 1 is exact (Sterbenz)
  const double f2 = f * f;
  double p = 1.0 / 23.0;
  p = p * f2 + 1.0 / 21.0;
  p = p * f2 + 1.0 / 19.0;
  p = p * f2 + 1.0 / 17.0;
  p = p * f2 + 1.0 / 15.0;
  p = p * f2 + 1.0 / 13.0;
  p = p * f2 + 1.0 / 11.0;
  p = p * f2 + 1.0 / 9.0;
  p = p * f2 + 1.0 / 7.0;
  p = p * f2 + 1.0 / 5.0;
  p = p * f2 + 1.0 / 3.0;
  const double r = 2.0 * f + 2.0 * f * (f2 * p);  // 2 atanh(f)
  return dk * kLn2Hi + (r + dk * kLn2Lo);
}

}  // namespace inklearn::simd
