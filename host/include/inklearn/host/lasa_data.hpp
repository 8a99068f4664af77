#pragma once
/// \file lasa_data.hpp
/// The LASA handwriting data set, read from its original MATLAB v5 `.mat` files (libmatio; see
/// ../shared/data/lasa/README.md): each file holds `demos`, a 1 x n cell of structs with fields
/// `pos` (2 x T, rows x and y) and `t` (1 x T), plus a scalar `dt`.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace inklearn::host {

/// One demonstration: T time stamps and T x 2 positions (x, y).
struct LasaDemo {
  Eigen::VectorXd time;
  Eigen::MatrixXd position;
};

/// One shape (one .mat file).
struct LasaShape {
  std::string name;  ///< file stem, e.g. "CShape"
  std::filesystem::path file;
  double dt = 0.0;              ///< the file's `dt` (mean time step), or the demos' mean step if absent
  std::vector<LasaDemo> demos;  ///< at least 2, all with the same sample count
};

/// Reads one shape. Checks: before libmatio reads anything, the file's MATLAB v5 layout (every
/// declared size backed by the file's bytes, within limits far above a LASA file; v4 and v7.3
/// files refused; host/src/io/mat5_layout.hpp); the file opens as a MAT file; `demos` exists and is a cell of
/// structs with double `pos` (2 x T) and `t` (1 x T); T >= 3 and equal in every demo; all values
/// finite; `t` strictly increasing; at least 2 demos.
/// \throws DataError naming the file, the demo and the broken rule.
LasaShape read_lasa_shape(const std::filesystem::path& mat_file);

/// Shape names (stems of the *.mat files) in `dir`, sorted. \throws DataError when `dir` is not a folder.
std::vector<std::string> list_lasa_shapes(const std::filesystem::path& dir);

/// Where the LASA .mat files are, in this order: `configured` (relative to `config_dir`),
/// $INKLEARN_LASA_DIR, then the first `<ancestor>/shared/data/lasa/mat` found walking up from
/// `config_dir` (the project keeps the data in ../shared beside the repository).
/// \throws DataError listing the places looked at when none is a folder.
std::filesystem::path resolve_lasa_dir(const std::optional<std::string>& configured,
                                       const std::filesystem::path& config_dir);

}  // namespace inklearn::host
