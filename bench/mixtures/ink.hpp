#pragma once
// Sample sets for the mixture benchmarks: ink pixels of a character image and synthetic curves.
#include <cstdint>
#include <string>

#include <Eigen/Core>

namespace inklearn::bench {

/// All pixels with gray < 128 of a PNG, as (col, row) rows. \throws std::runtime_error if unreadable.
Eigen::MatrixXd ink_pixels(const std::string& png);

/// N samples of an S curve (one period of a sine, 240 px long, amplitude 50 px) with a normal
/// offset of standard deviation 2 px, deterministic for a seed.
Eigen::MatrixXd s_curve(int n, std::uint64_t seed);

}  // namespace inklearn::bench
