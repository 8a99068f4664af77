#pragma once
/// \file exp.hpp
/// exp_nonpositive: e^x for x <= 0 in plain arithmetic that GCC vectorises inside a cloned loop
/// (clones.hpp), where a call to std::exp would stay one scalar call per value. Used by the log-sum-exp
/// of the gmm plugin's E-step and of curved-em's E-step. Compile its users with -ffp-contract=off
/// when a result must not depend on the CPU (the polynomial then rounds the same in every clone).
#include <bit>
#include <cstdint>

namespace inklearn::simd {

/// e^x for x <= 0: x = n ln 2 + r with |r| <= ln 2 / 2 (Cody-Waite split of ln 2), e^r by its
/// Taylor polynomial of degree 13 (truncation below 1e-17 relative), 2^n built in the exponent
/// bits. Within 1 unit in the last place of std::exp, and equal to it for about 90 % of arguments
/// (tests/math_tests.cpp); exp(0) is exactly 1;
/// x below -708 (where 2^n would leave the normal range) gives 0, and NaN stays NaN.
[[gnu::always_inline]] inline double exp_nonpositive(double x) {
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 0x3FE62E42FEE00000: n kLn2Hi is exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kShifter = 6755399441055744.0;  // 1.5 2^52: adding it rounds to an integer
  const double shifted = x * kLog2e + kShifter;
  const double n = shifted - kShifter;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;
  double p = 1.0 / 6227020800.0;  // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const std::int64_t exponent = std::bit_cast<std::int64_t>(shifted) - std::bit_cast<std::int64_t>(kShifter);
  const double scale = std::bit_cast<double>((exponent + 1023) << 52);
  return x < -708.0 ? 0.0 : p * scale;
}

}  // namespace inklearn::simd
