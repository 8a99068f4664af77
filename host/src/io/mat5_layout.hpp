#pragma once
// A check of a MATLAB v5 .mat file's layout, run before libmatio sees the file (read_lasa_shape).
//
// matio trusts the sizes a file declares: it allocates an array's memory from its declared
// dimensions (a cell's element pointers and a struct's fields already while reading the variable
// list, Mat_VarReadNextInfo; a numeric array's data in Mat_VarRead, and in the info pass for small
// fields of compressed variables), and it follows nested cells and structs by recursion. A damaged
// file of a few hundred bytes can so make it allocate gigabytes (docs/reliability.md). This walk
// reads every data element's tag the way matio will, and refuses the file unless every declared
// size is backed by bytes that are really there, within limits far above a LASA shape file.
#include <cstddef>
#include <cstdint>
#include <filesystem>

namespace inklearn::host {

/// Limits of check_mat5_layout. A LASA shape file is ~350 KiB; its variable `demos` inflates to
/// ~390 KiB and declares as much memory (7 structs of pos, t, vel, acc, dt: 2 x 1000 doubles at
/// most), 44 arrays in all, nested 3 deep (cell, struct, double).
struct Mat5Limits {
  std::uint64_t max_file_bytes = 64ull << 20;       ///< the file's size
  std::uint64_t max_variable_bytes = 64ull << 20;   ///< one variable: its inflated size when compressed,
                                                    ///< and the memory its arrays declare (elements x size)
  std::uint64_t max_inflated_bytes = 256ull << 20;  ///< all compressed variables of the file together, inflated
  std::size_t max_arrays = 65536;                   ///< arrays in the file, counting every cell and field
  int max_depth = 8;                                ///< nesting of cells and structs (a variable is depth 1)
};

/// Walks the whole file: the 128-byte MATLAB 5.0 header (v4 and v7.3/HDF5 files are refused),
/// then every variable (miMATRIX, or miCOMPRESSED inflated with zlib) with its array flags,
/// dimensions, name and contents, recursively for cells and structs. Refused, with a DataError
/// naming `file`, the variable (e.g. `demos{3}.pos`) and the declared and available sizes: a tag
/// that runs past its parent or the end of the file; declared elements (dims product x stored
/// element size) that the data element does not hold; a cell or struct with more elements than
/// its bytes can hold; sparse, object, function-handle and opaque arrays (no LASA file has them);
/// damaged compressed data; and anything over `limits`.
void check_mat5_layout(const std::filesystem::path& file, const Mat5Limits& limits = {});

}  // namespace inklearn::host
