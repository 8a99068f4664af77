#pragma once
/// \file common.hpp
/// Shared pieces of the Python module `_inklearn` (docs/python.md): JSON <-> Python conversion,
/// the module's plugin registry and the per-file binding functions.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "inklearn/core/loader.hpp"

namespace inklearn::python {

namespace py = pybind11;

/// A JSON value as the Python object json.loads would give (dict, list, str, int, float, bool, None).
py::object to_python(const nlohmann::json& j);
/// A Python value (dict with str keys, list/tuple, str, bool, int, float, None, numpy scalars and
/// arrays) as JSON. \throws ConfigError naming `where` for anything else.
nlohmann::json to_json(const py::handle& value, const std::string& where);
/// The keyword arguments of a call as a JSON object (every key a plugin parameter).
nlohmann::json kwargs_json(const py::kwargs& kwargs);

/// An integer argument `name` of a call (a Python int or numpy integer) within [lo, hi].
/// \throws py::type_error for a non-integer, ConfigError naming `name`, the value and the range.
long long int_arg(const py::handle& value, const char* name, long long lo, long long hi);
/// A run seed argument (an integer in [0, 2^64 - 1]). \throws as int_arg.
std::uint64_t seed_arg(const py::handle& value, const char* name);
/// `value` when it is finite. \throws ConfigError naming `name` and the value for NaN or infinity.
double finite_arg(double value, const char* name);

/// The folders the module loads plugins from, in order: those set by set_plugin_dirs (the
/// package's own plugin folder, then any folder the user added), then each folder of
/// $INKLEARN_PLUGIN_PATH as it was when the registry was created.
std::vector<std::filesystem::path> search_path();
/// The module's own folders (without $INKLEARN_PLUGIN_PATH: the host adds that itself).
const std::vector<std::filesystem::path>& module_plugin_dirs();
/// Replaces the module's folders; the registry is rebuilt on its next use.
void set_plugin_dirs(std::vector<std::filesystem::path> dirs);
/// The registry over search_path(), created on first use. Call with the GIL held; the returned
/// pointer stays valid (and its plugins loaded) for as long as it is held.
std::shared_ptr<const PluginRegistry> registry();

/// A float64 array as an N x D column-major matrix: a 1-D array of N values is N x 1.
/// \throws DataError naming `what` for more than 2 dimensions.
Eigen::MatrixXd matrix_from(const py::array_t<double, py::array::forcecast>& a, const char* what);
/// The N x D samples of a call: a view of the caller's array when it is a 2-D float64 array in
/// Fortran order (core's column-major layout), otherwise one converted copy (C order, other
/// dtypes, strided views). Holds a reference to the array, so the view outlives a released GIL.
class SampleMatrix {
 public:
  /// \throws DataError naming `what` when `x` is not a 2-D array of numbers.
  SampleMatrix(const py::handle& x, const char* what);
  Eigen::Map<const Eigen::MatrixXd> matrix() const { return {view_, rows_, cols_}; }
  bool copied() const { return owned_.size() > 0; }

 private:
  py::array array_;
  Eigen::MatrixXd owned_;
  const double* view_ = nullptr;
  Eigen::Index rows_ = 0, cols_ = 0;
};

/// K matrices of equal size as a K x R x C array.
py::array_t<double> stack(const std::vector<Eigen::MatrixXd>& matrices, Eigen::Index rows, Eigen::Index cols);

void bind_errors(py::module_& m);
void bind_mixture(py::module_& m);
void bind_regression(py::module_& m);
void bind_primitive(py::module_& m);
void bind_host(py::module_& m);

}  // namespace inklearn::python
