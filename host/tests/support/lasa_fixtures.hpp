#pragma once
// Test fixtures: synthetic LASA-like demonstrations and .mat files in the LASA layout (a 1 x n
// cell `demos` of structs {pos 2 x T, t 1 x T} plus a scalar `dt`), written with matio.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "inklearn/host/lasa_data.hpp"

namespace inklearn::test {

/// `n` noisy copies of a smooth S-like curve ending at (0, 0), `samples` points each, over 2 s.
std::vector<host::LasaDemo> synthetic_demos(int n, int samples, std::uint64_t seed = 7);

/// Writes `demos` as a LASA .mat file. With `include_demos` false the file holds only `dt`.
void write_lasa_mat(const std::filesystem::path& file, const std::vector<host::LasaDemo>& demos,
                    bool include_demos = true);

/// Damaged LASA files whose declared sizes are not backed by their bytes (docs/reliability.md).
enum class DamagedMat {
  kHugeCell,   ///< `demos` declares 1 x 350000000 cells and holds none (184 bytes)
  kHugePos,    ///< demos{1}.pos declares 2 x 175000000 doubles and holds 2 x 4 (compressed)
  kShortPos,   ///< demos{2}.pos declares 2 x 5 doubles and holds 2 x 4
  kDeepCells,  ///< `demos` is a cell in a cell ... 20 deep
  kTruncated,  ///< a good file cut in the middle of `demos`
  kV73Header,  ///< a MATLAB v7.3 (HDF5) header
};

/// Writes a damaged file of `kind`, byte by byte (matio does not write such files).
void write_damaged_lasa_mat(const std::filesystem::path& file, DamagedMat kind);

/// Writes the bad-data set into `dir`: NoDemos.mat, NanDemo.mat, OneDemo.mat, NotMat.mat (text),
/// HugeCell.mat (DamagedMat::kHugeCell), and two good shapes: Synthetic.mat (7 demos of 200
/// samples), Synthetic2.mat (5 demos of 150).
void write_fixture_set(const std::filesystem::path& dir);

}  // namespace inklearn::test
