#include "inklearn/host/lasa_data.hpp"

#include <matio.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "inklearn/core/errors.hpp"
#include "io/mat5_layout.hpp"

namespace inklearn::host {
namespace {

namespace fs = std::filesystem;

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};

std::string dims_of(const matvar_t* v) {
  std::string out;
  for (int i = 0; i < v->rank; ++i) out += (i == 0 ? "" : " x ") + std::to_string(v->dims[i]);
  return out;
}

std::size_t element_count(const matvar_t* v) {
  std::size_t n = 1;
  for (int i = 0; i < v->rank; ++i) n *= v->dims[i];
  return n;
}

// A real double matrix field of a demo struct, with the expected row count.
const double* double_field(matvar_t* demo, const char* name, std::size_t rows, std::size_t& columns,
                           const std::string& where) {
  matvar_t* f = Mat_VarGetStructFieldByName(demo, name, 0);
  if (f == nullptr) throw DataError(where + ": has no field '" + name + "'");
  if (f->class_type != MAT_C_DOUBLE || f->isComplex || f->rank != 2 || f->data == nullptr)
    throw DataError(where + ": field '" + name + "' must be a real double matrix");
  if (f->dims[0] != rows)
    throw DataError(where + ": field '" + name + "' is " + dims_of(f) + ", expected " + std::to_string(rows) + " x T");
  columns = f->dims[1];
  return static_cast<const double*>(f->data);
}

// matio reads a struct's fields and a cell's elements through its data pointer and field names
// without checking them; a corrupt file can leave either null (found by fuzzing). True when the
// container holds `slots` element pointers and, for a struct, every field name.
bool container_intact(const matvar_t* v, std::size_t slots) {
  if (v->data == nullptr || v->nbytes < slots * sizeof(matvar_t*)) return false;
  if (v->class_type != MAT_C_STRUCT) return true;
  char* const* names = Mat_VarGetStructFieldnames(v);
  const unsigned n = Mat_VarGetNumberOfFields(const_cast<matvar_t*>(v));
  if (names == nullptr && n > 0) return false;
  for (unsigned i = 0; i < n; ++i)
    if (names[i] == nullptr) return false;
  return true;
}

LasaDemo read_demo(matvar_t* cell, const std::string& where) {
  if (cell == nullptr || cell->class_type != MAT_C_STRUCT || element_count(cell) != 1)
    throw DataError(where + ": must be a 1 x 1 struct with fields pos and t");
  if (!container_intact(cell, Mat_VarGetNumberOfFields(cell)))
    throw DataError(where + ": the struct is damaged (its fields cannot be read)");
  std::size_t n_pos = 0;
  std::size_t n_t = 0;
  const double* pos = double_field(cell, "pos", 2, n_pos, where);
  const double* t = double_field(cell, "t", 1, n_t, where);
  if (n_pos != n_t)
    throw DataError(where + ": pos has " + std::to_string(n_pos) + " samples but t has " + std::to_string(n_t));
  if (n_t < 3) throw DataError(where + ": has " + std::to_string(n_t) + " samples; at least 3 are needed");
  LasaDemo demo;
  demo.time.resize(static_cast<Eigen::Index>(n_t));
  demo.position.resize(static_cast<Eigen::Index>(n_t), 2);
  for (std::size_t i = 0; i < n_t; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    demo.time[r] = t[i];
    demo.position(r, 0) = pos[2 * i];  // column-major 2 x T: (x_i, y_i) are adjacent
    demo.position(r, 1) = pos[2 * i + 1];
    if (!std::isfinite(t[i]) || !std::isfinite(pos[2 * i]) || !std::isfinite(pos[2 * i + 1]))
      throw DataError(where + ": sample " + std::to_string(i + 1) + " is not finite (NaN or infinity in pos or t)");
    if (i > 0 && !(t[i] > t[i - 1]))
      throw DataError(where + ": t is not strictly increasing at sample " + std::to_string(i + 1));
  }
  return demo;
}

std::string variable_names(mat_t* mat) {
  std::string names;
  Mat_Rewind(mat);
  while (matvar_t* v = Mat_VarReadNextInfo(mat)) {
    names += (names.empty() ? "" : ", ") + std::string(v->name != nullptr ? v->name : "?");
    Mat_VarFree(v);
  }
  return names.empty() ? "none" : names;
}

}  // namespace

LasaShape read_lasa_shape(const fs::path& mat_file) {
  const std::string file = mat_file.string();
  if (!fs::is_regular_file(mat_file)) throw DataError(file + ": no such LASA .mat file");
  // matio allocates what the file declares (a cell's element pointers already in its variable
  // list, an array's data from its dimensions) before it reads the bytes, so a damaged file of a
  // few hundred bytes could make it allocate gigabytes: the layout is checked first, without matio.
  check_mat5_layout(mat_file);
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(file.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw DataError(file + ": not a readable MATLAB .mat file");
  std::unique_ptr<matvar_t, VarFreer> demos(Mat_VarRead(mat.get(), "demos"));
  if (!demos)
    throw DataError(file +
                    ": no variable 'demos' (a LASA file holds a 1 x n cell 'demos' of structs with pos and t); "
                    "variables found: " +
                    variable_names(mat.get()));
  if (demos->class_type != MAT_C_CELL)
    throw DataError(file + ": 'demos' must be a cell array of structs, it is " + dims_of(demos.get()) +
                    " of another class");
  const std::size_t n = element_count(demos.get());
  if (!container_intact(demos.get(), n))
    throw DataError(file + ": the cell array 'demos' is damaged (no element data)");
  LasaShape shape;
  shape.name = mat_file.stem().string();
  shape.file = mat_file;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string where = file + ": demos{" + std::to_string(i + 1) + "}";
    shape.demos.push_back(read_demo(Mat_VarGetCell(demos.get(), static_cast<int>(i)), where));
    if (shape.demos.back().time.size() != shape.demos.front().time.size())
      throw DataError(where + ": has " + std::to_string(shape.demos.back().time.size()) + " samples, demos{1} has " +
                      std::to_string(shape.demos.front().time.size()) + "; all demos must have the same count");
  }
  if (shape.demos.size() < 2)
    throw DataError(file + ": has " + std::to_string(shape.demos.size()) +
                    " demonstration(s); learning a shape needs at least 2");
  std::unique_ptr<matvar_t, VarFreer> dt(Mat_VarRead(mat.get(), "dt"));
  if (dt && dt->class_type == MAT_C_DOUBLE && !dt->isComplex && element_count(dt.get()) == 1 && dt->data != nullptr &&
      std::isfinite(*static_cast<const double*>(dt->data)) && *static_cast<const double*>(dt->data) > 0.0) {
    shape.dt = *static_cast<const double*>(dt->data);
  } else {
    double sum = 0.0;
    for (const auto& d : shape.demos)
      sum += (d.time[d.time.size() - 1] - d.time[0]) / static_cast<double>(d.time.size() - 1);
    shape.dt = sum / static_cast<double>(shape.demos.size());
  }
  return shape;
}

namespace {
// Why a path is not a folder: "does not exist", or "is a file, not a folder".
std::string missing_or_file(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec) ? "is a file, not a folder" : "does not exist";
}
}  // namespace

std::vector<std::string> list_lasa_shapes(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw DataError(dir.string() + ": the LASA data folder " + missing_or_file(dir));
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().extension() == ".mat") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

fs::path resolve_lasa_dir(const std::optional<std::string>& configured, const fs::path& config_dir) {
  if (configured) {
    const fs::path p = fs::path(*configured).is_absolute() ? fs::path(*configured) : config_dir / *configured;
    if (!fs::is_directory(p))
      throw DataError("/data/lasa_dir: the LASA data folder " + p.lexically_normal().string() + " " +
                      missing_or_file(p));
    return p.lexically_normal();
  }
  if (const char* env = std::getenv("INKLEARN_LASA_DIR"); env != nullptr && *env != '\0') {
    if (!fs::is_directory(env))
      throw DataError(std::string("$INKLEARN_LASA_DIR: the LASA data folder ") + env + " " + missing_or_file(env));
    return fs::path(env);
  }
  std::string looked;
  for (fs::path p = fs::absolute(config_dir).lexically_normal();; p = p.parent_path()) {
    const fs::path candidate = p / "shared" / "data" / "lasa" / "mat";
    if (fs::is_directory(candidate)) return candidate;
    looked += "\n  " + candidate.string();
    if (p == p.root_path() || p.parent_path() == p) break;
  }
  throw DataError(
      "cannot find the LASA data: no data.lasa_dir in the config, no $INKLEARN_LASA_DIR, and no "
      "shared/data/lasa/mat above the config file; looked at:" +
      looked);
}

}  // namespace inklearn::host
