/// \file module.cpp
/// The module `_inklearn`: exceptions, JSON conversion and the plugin registry. The bindings
/// themselves are in mixture.cpp, regression.cpp, primitive.cpp and host.cpp.
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <string>

#include <pybind11/stl.h>

#include "common.hpp"
#include "inklearn/core/errors.hpp"

namespace inklearn::python {
namespace {

std::mutex registry_mutex;
std::vector<std::filesystem::path> plugin_dirs;
std::shared_ptr<const PluginRegistry> current_registry;

std::vector<std::filesystem::path> env_dirs() {
  std::vector<std::filesystem::path> out;
  if (const char* env = std::getenv("INKLEARN_PLUGIN_PATH")) {
    std::istringstream in(env);
    std::string item;
    while (std::getline(in, item, ':'))
      if (!item.empty()) out.emplace_back(item);
  }
  return out;
}

// The exception classes, created once; Python keeps them alive in the module's dict.
PyObject* new_exception(py::module_& m, const char* name, PyObject* base, PyObject* second, const char* doc) {
  const std::string qualified = std::string("inklearn.") + name;
  py::tuple bases =
      second != nullptr ? py::make_tuple(py::handle(base), py::handle(second)) : py::make_tuple(py::handle(base));
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return type;
}

}  // namespace

std::vector<std::filesystem::path> search_path() {
  std::vector<std::filesystem::path> out = plugin_dirs;
  for (auto& d : env_dirs()) out.push_back(std::move(d));
  return out;
}

const std::vector<std::filesystem::path>& module_plugin_dirs() { return plugin_dirs; }

void set_plugin_dirs(std::vector<std::filesystem::path> dirs) {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  plugin_dirs = std::move(dirs);
  current_registry.reset();
}

std::shared_ptr<const PluginRegistry> registry() {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  if (!current_registry) {
    auto fresh = std::make_shared<PluginRegistry>();
    for (const auto& dir : search_path()) fresh->add_directory(dir);
    current_registry = std::move(fresh);
  }
  return current_registry;
}

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& v : j) out.append(to_python(v));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : j.items()) out[py::str(k)] = to_python(v);
      return out;
    }
    default:
      return py::none();  // binary and discarded values do not occur in inklearn documents
  }
}

namespace {

// The decimal text of a Python int, shortened when long (Python refuses str() of a number of more
// than 4300 digits).
std::string int_text(const py::handle& i) {
  std::string text;
  try {
    text = py::str(i).cast<std::string>();
  } catch (const py::error_already_set&) {
    return "an integer of more than 4300 digits";
  }
  return text.size() > 40 ? text.substr(0, 20) + "..." + " (an integer of " + std::to_string(text.size()) + " digits)"
                          : text;
}

// A Python int as JSON: int64, else uint64, else (beyond both) the nearest double, so that the
// plugin's parameter table names its own range for it ("Expected number less than or equal to
// 1000"); an int beyond any double is refused here.
nlohmann::json int_json(const py::handle& value, const std::string& where) {
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
  if (v == -1 && PyErr_Occurred() != nullptr) throw py::error_already_set();
  if (overflow == 0) return static_cast<std::int64_t>(v);
  if (overflow > 0) {
    const unsigned long long u = PyLong_AsUnsignedLongLong(value.ptr());
    if (!(u == static_cast<unsigned long long>(-1) && PyErr_Occurred() != nullptr))
      return static_cast<std::uint64_t>(u);
    PyErr_Clear();
  }
  const double d = PyLong_AsDouble(value.ptr());
  if (d == -1.0 && PyErr_Occurred() != nullptr) {
    PyErr_Clear();
    throw ConfigError(where + ": " + int_text(value) + " is too large for any parameter");
  }
  return d;
}

}  // namespace

namespace {

// `value` as a Python int (floats and non-integers are a TypeError naming the argument).
py::object integer_of(const py::handle& value, const char* name) {
  if (py::isinstance<py::float_>(value) || PyIndex_Check(value.ptr()) == 0)
    throw py::type_error(std::string(name) + ": expected an integer, got " +
                         py::str(value.get_type().attr("__name__")).cast<std::string>() + " " +
                         py::repr(value).cast<std::string>().substr(0, 80));
  auto i = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!i) throw py::error_already_set();
  return i;
}

}  // namespace

long long int_arg(const py::handle& value, const char* name, long long lo, long long hi) {
  const py::object i = integer_of(value, name);
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (v == -1 && PyErr_Occurred() != nullptr) throw py::error_already_set();
  if (overflow != 0 || v < lo || v > hi)
    throw ConfigError(std::string(name) + ": " + int_text(i) + " is out of range; expected an integer in [" +
                      std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

std::uint64_t seed_arg(const py::handle& value, const char* name) {
  const py::object i = integer_of(value, name);
  const unsigned long long u = PyLong_AsUnsignedLongLong(i.ptr());
  if (u == static_cast<unsigned long long>(-1) && PyErr_Occurred() != nullptr) {
    PyErr_Clear();
    throw ConfigError(std::string(name) + ": " + int_text(i) +
                      " is out of range; expected an integer in [0, 18446744073709551615]");
  }
  return static_cast<std::uint64_t>(u);
}

double finite_arg(double value, const char* name) {
  if (!std::isfinite(value))
    throw ConfigError(std::string(name) + ": " +
                      (std::isnan(value) ? "nan"
                       : value > 0       ? "inf"
                                         : "-inf") +
                      " is not a finite number");
  return value;
}

nlohmann::json to_json(const py::handle& value, const std::string& where) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::int_>(value)) return int_json(value, where);
  if (py::isinstance<py::float_>(value)) {
    const double d = value.cast<double>();
    if (!std::isfinite(d))
      throw ConfigError(where + ": " +
                        (std::isnan(d) ? "nan"
                         : d > 0       ? "inf"
                                       : "-inf") +
                        " is not a finite number (a parameter must be finite)");
    return d;
  }
  if (py::isinstance<py::dict>(value)) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [k, v] : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k)) throw ConfigError(where + ": keys must be strings");
      const std::string key = k.cast<std::string>();
      out[key] = to_json(v, where + "/" + key);
    }
    return out;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    nlohmann::json out = nlohmann::json::array();
    std::size_t i = 0;
    for (const auto& v : value) out.push_back(to_json(v, where + "/" + std::to_string(i++)));
    return out;
  }
  if (py::isinstance<py::array>(value)) {  // numpy scalars and arrays: through their Python values
    const py::array a = value.cast<py::array>();
    const py::object plain = a.attr("tolist")();
    if (a.dtype().kind() == 'b' || a.dtype().kind() == 'i' || a.dtype().kind() == 'u' || a.dtype().kind() == 'f')
      return to_json(plain, where);
  }
  if (py::hasattr(value, "dtype") && py::hasattr(value, "item")) return to_json(value.attr("item")(), where);
  throw ConfigError(where + ": a " + py::str(value.get_type().attr("__name__")).cast<std::string>() +
                    " cannot be a parameter value (use bool, int, float, str, list, dict or None)");
}

nlohmann::json kwargs_json(const py::kwargs& kwargs) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [k, v] : kwargs) {
    const std::string key = k.cast<std::string>();
    out[key] = to_json(v, "/" + key);
  }
  return out;
}

Eigen::MatrixXd matrix_from(const py::array_t<double, py::array::forcecast>& a, const char* what) {
  if (a.ndim() < 1 || a.ndim() > 2)
    throw DataError(std::string(what) + ": expected a 1-D or 2-D array, got " + std::to_string(a.ndim()) +
                    " dimensions");
  const Eigen::Index rows = a.shape(0), cols = a.ndim() == 2 ? a.shape(1) : 1;
  const Eigen::Index row_step = a.strides(0) / static_cast<py::ssize_t>(sizeof(double));
  const Eigen::Index col_step = a.ndim() == 2 ? a.strides(1) / static_cast<py::ssize_t>(sizeof(double)) : 1;
  using Stride = Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>;
  return Eigen::Map<const Eigen::MatrixXd, 0, Stride>(a.data(), rows, cols, Stride(col_step, row_step));
}

SampleMatrix::SampleMatrix(const py::handle& x, const char* what) {
  // A float64 array in Fortran order is already the column-major N x D matrix core reads.
  if (py::isinstance<py::array_t<double, py::array::f_style>>(x)) {
    array_ = py::reinterpret_borrow<py::array>(x);
    if (array_.ndim() == 2) {
      view_ = static_cast<const double*>(array_.data());
      rows_ = array_.shape(0);
      cols_ = array_.shape(1);
      return;
    }
  }
  const auto a = py::array_t<double, py::array::forcecast>::ensure(x);
  if (!a) throw DataError(std::string(what) + ": expected an array of numbers");
  if (a.ndim() != 2)
    throw DataError(std::string(what) + ": expected a 2-D array (n_samples, n_features), got " +
                    std::to_string(a.ndim()) + " dimensions");
  owned_ = matrix_from(a, what);
  view_ = owned_.data();
  rows_ = owned_.rows();
  cols_ = owned_.cols();
}

py::array_t<double> stack(const std::vector<Eigen::MatrixXd>& matrices, Eigen::Index rows, Eigen::Index cols) {
  py::array_t<double> out(
      {static_cast<py::ssize_t>(matrices.size()), static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  auto w = out.mutable_unchecked<3>();
  for (std::size_t k = 0; k < matrices.size(); ++k)
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) w(static_cast<py::ssize_t>(k), i, j) = matrices[k](i, j);
  return out;
}

void bind_errors(py::module_& m) {
  static PyObject* base = new_exception(m, "Error", PyExc_Exception, nullptr,
                                        "Base of every inklearn error; str() is the message the CLI prints.");
  static PyObject* config =
      new_exception(m, "ConfigError", base, PyExc_ValueError, "A parameter, config or argument value is invalid.");
  static PyObject* data =
      new_exception(m, "DataError", base, PyExc_ValueError, "Input data is missing, malformed or degenerate.");
  static PyObject* load = new_exception(m, "PluginLoadError", base, PyExc_RuntimeError,
                                        "A plugin could not be found, loaded or instantiated.");
  static PyObject* algorithm = new_exception(m, "AlgorithmError", base, PyExc_RuntimeError,
                                             "An algorithm could not produce a valid result from valid input.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      PyErr_SetString(config, e.what());
    } catch (const DataError& e) {
      PyErr_SetString(data, e.what());
    } catch (const PluginLoadError& e) {
      PyErr_SetString(load, e.what());
    } catch (const AlgorithmError& e) {
      PyErr_SetString(algorithm, e.what());
    } catch (const Error& e) {
      PyErr_SetString(base, e.what());
    }
  });
}

}  // namespace inklearn::python

PYBIND11_MODULE(_inklearn, m) {
  namespace ip = inklearn::python;
  namespace py = pybind11;
  m.doc() = "inklearn's plugins from Python: the compiled core of the inklearn package (docs/python.md).";
  ip::bind_errors(m);
  m.def(
      "set_plugin_dirs",
      [](const std::vector<std::string>& dirs) {
        ip::set_plugin_dirs(std::vector<std::filesystem::path>(dirs.begin(), dirs.end()));
      },
      py::arg("dirs"),
      "Sets the module's plugin folders (searched before $INKLEARN_PLUGIN_PATH); plugins are reloaded on next use.");
  m.def(
      "plugin_dirs",
      [] {
        std::vector<std::string> out;
        for (const auto& d : ip::module_plugin_dirs()) out.push_back(d.string());
        return out;
      },
      "The module's own plugin folders (without $INKLEARN_PLUGIN_PATH).");
  m.def(
      "search_path",
      [] {
        std::vector<std::string> out;
        for (const auto& d : ip::search_path()) out.push_back(d.string());
        return out;
      },
      "Every folder plugins are loaded from, in order.");
  ip::bind_mixture(m);
  ip::bind_regression(m);
  ip::bind_primitive(m);
  ip::bind_host(m);
}
