#include "lasa_fixtures.hpp"

#include <matio.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "inklearn/core/rng.hpp"

namespace inklearn::test {

std::vector<host::LasaDemo> synthetic_demos(int n, int samples, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<host::LasaDemo> demos;
  for (int d = 0; d < n; ++d) {
    const double amp = 10.0 * (1.0 + 0.05 * rng.normal()), wobble = 0.5 * rng.normal();
    host::LasaDemo demo;
    demo.time = Eigen::VectorXd::LinSpaced(samples, 0.0, 2.0);
    demo.position.resize(samples, 2);
    for (int i = 0; i < samples; ++i) {
      const double s = 1.0 - static_cast<double>(i) / (samples - 1);  // 1 -> 0: ends at the origin
      demo.position(i, 0) = -30.0 * s + wobble * std::sin(M_PI * s);
      demo.position(i, 1) = amp * std::sin(2.0 * M_PI * s);
    }
    demos.push_back(std::move(demo));
  }
  return demos;
}

void write_lasa_mat(const std::filesystem::path& file, const std::vector<host::LasaDemo>& demos, bool include_demos) {
  mat_t* mat = Mat_CreateVer(file.string().c_str(), nullptr, MAT_FT_MAT5);
  if (mat == nullptr) throw std::runtime_error("cannot create " + file.string());
  if (include_demos) {
    size_t cell_dims[2] = {1, demos.size()};
    matvar_t* cell = Mat_VarCreate("demos", MAT_C_CELL, MAT_T_CELL, 2, cell_dims, nullptr, 0);
    const char* fields[] = {"pos", "t"};
    for (std::size_t i = 0; i < demos.size(); ++i) {
      const auto& d = demos[i];
      const std::size_t t_len = static_cast<std::size_t>(d.time.size());
      std::vector<double> pos(2 * t_len);
      for (std::size_t k = 0; k < t_len; ++k) {
        pos[2 * k] = d.position(static_cast<Eigen::Index>(k), 0);
        pos[2 * k + 1] = d.position(static_cast<Eigen::Index>(k), 1);
      }
      size_t one[2] = {1, 1}, pos_dims[2] = {2, t_len}, t_dims[2] = {1, t_len};
      matvar_t* st = Mat_VarCreateStruct(nullptr, 2, one, fields, 2);
      Mat_VarSetStructFieldByName(st, "pos", 0,
                                  Mat_VarCreate("pos", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, pos_dims, pos.data(), 0));
      Mat_VarSetStructFieldByName(
          st, "t", 0, Mat_VarCreate("t", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, t_dims, const_cast<double*>(d.time.data()), 0));
      Mat_VarSetCell(cell, static_cast<int>(i), st);
    }
    Mat_VarWrite(mat, cell, MAT_COMPRESSION_NONE);
    Mat_VarFree(cell);
  }
  double dt = 0.01;
  size_t scalar[2] = {1, 1};
  matvar_t* dt_var = Mat_VarCreate("dt", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, scalar, &dt, 0);
  Mat_VarWrite(mat, dt_var, MAT_COMPRESSION_NONE);
  Mat_VarFree(dt_var);
  Mat_Close(mat);
}

namespace {

// A MATLAB v5 file built element by element (little-endian), for the damaged files.
using Bytes = std::string;

void put32(Bytes& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b += static_cast<char>((v >> (8 * i)) & 0xffu);
}

Bytes element(std::uint32_t type, Bytes data) {
  Bytes b;
  put32(b, type);
  put32(b, static_cast<std::uint32_t>(data.size()));
  data.resize((data.size() + 7) / 8 * 8, '\0');
  return b + data;
}

Bytes words(std::initializer_list<std::uint32_t> values) {
  Bytes b;
  for (const std::uint32_t v : values) put32(b, v);
  return b;
}

// miMATRIX of class `cls` (1 cell, 2 struct, 6 double) with 2 dimensions, a name and `body`.
Bytes matrix(std::uint32_t cls, std::uint32_t rows, std::uint32_t columns, const std::string& name, const Bytes& body) {
  const Bytes inner = element(6, words({cls, 0})) + element(5, words({rows, columns})) + element(1, name) + body;
  return words({14, static_cast<std::uint32_t>(inner.size())}) + inner;
}

Bytes doubles(std::uint32_t rows, std::uint32_t columns, std::size_t count) {
  Bytes data;
  for (std::size_t i = 0; i < count; ++i) {
    const double v = 0.25 * static_cast<double>(i);
    data.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  return matrix(6, rows, columns, "", element(9, data));
}

// A demo struct {pos, t} of 4 samples whose pos declares 2 x `pos_columns`.
Bytes demo(std::uint32_t pos_columns) {
  Bytes names("pos\0\0\0\0\0t\0\0\0\0\0\0\0", 16);
  const Bytes fields = words({(4u << 16) | 5u, 8}) + element(1, names) + doubles(2, pos_columns, 8) + doubles(1, 4, 4);
  return matrix(2, 1, 1, "", fields);
}

Bytes header(std::uint16_t version) {
  Bytes h = "MATLAB 5.0 MAT-file, a damaged LASA file of the inklearn tests";
  h.resize(124, ' ');
  h.replace(116, 8, 8, '\0');
  h += static_cast<char>(version & 0xffu);
  h += static_cast<char>(version >> 8);
  return h + "IM";
}

Bytes compressed(const Bytes& m) {
  uLongf n = compressBound(static_cast<uLong>(m.size()));
  Bytes z(n, '\0');
  if (compress(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(m.data()),
               static_cast<uLong>(m.size())) != Z_OK)
    throw std::runtime_error("zlib compress failed");
  z.resize(n);
  return words({15, static_cast<std::uint32_t>(n)}) + z;
}

}  // namespace

void write_damaged_lasa_mat(const std::filesystem::path& file, DamagedMat kind) {
  const Bytes dt = matrix(6, 1, 1, "dt", element(9, Bytes("\x7b\x14\xae\x47\xe1\x7a\x84\x3f", 8)));
  Bytes body;
  switch (kind) {
    case DamagedMat::kHugeCell:
      body = matrix(1, 1, 350000000, "demos", "");
      break;
    case DamagedMat::kHugePos:
      body = compressed(matrix(1, 1, 2, "demos", demo(175000000) + demo(4))) + dt;
      break;
    case DamagedMat::kShortPos:
      body = matrix(1, 1, 2, "demos", demo(4) + demo(5)) + dt;
      break;
    case DamagedMat::kDeepCells: {
      body = doubles(1, 1, 1);
      for (int i = 0; i < 20; ++i) body = matrix(1, 1, 1, i == 19 ? "demos" : "", body);
      break;
    }
    case DamagedMat::kTruncated:
      body = (matrix(1, 1, 2, "demos", demo(4) + demo(4)) + dt).substr(0, 200);
      break;
    case DamagedMat::kV73Header:
      body = matrix(1, 1, 2, "demos", demo(4) + demo(4)) + dt;
      break;
  }
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << header(kind == DamagedMat::kV73Header ? 0x0200 : 0x0100) << body;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

void write_fixture_set(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const auto good = synthetic_demos(7, 200);
  write_lasa_mat(dir / "Synthetic.mat", good);
  write_lasa_mat(dir / "Synthetic2.mat", synthetic_demos(5, 150, 8));
  write_lasa_mat(dir / "NoDemos.mat", good, false);
  auto with_nan = good;
  with_nan[3].position(17, 1) = std::numeric_limits<double>::quiet_NaN();
  write_lasa_mat(dir / "NanDemo.mat", with_nan);
  write_lasa_mat(dir / "OneDemo.mat", {good.front()});
  std::ofstream(dir / "NotMat.mat") << "this is not a MATLAB file\n";
  write_damaged_lasa_mat(dir / "HugeCell.mat", DamagedMat::kHugeCell);
}

}  // namespace inklearn::test
