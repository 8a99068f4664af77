#include "lasa_fixtures.hpp"

#include <matio.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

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
}

}  // namespace inklearn::test
