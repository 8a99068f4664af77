#pragma once
/// \file rng.hpp
/// Deterministic random numbers. std::mt19937_64 is specified bit-exactly by the standard, but
/// the std distributions are not; these helpers are, so a seed gives the same numbers with any
/// standard library.
#include <cmath>
#include <cstdint>
#include <random>

namespace inklearn {

/// A seeded 64-bit Mersenne Twister with portable uniform draws.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform double in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform integer in [0, n), n > 0 (Lemire-free simple rejection; unbiased).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t r;
    do r = engine_();
    while (r >= limit);
    return r % n;
  }
  /// Standard normal draw (Box-Muller, deterministic).
  double normal();
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

inline double Rng::normal() {
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace inklearn
