/// \file module.cpp
/// The module `_inklearn`: exceptions, JSON conversion and the plugin registry. The bindings
/// themselves are in mixture.cpp, regression.cpp, primitive.cpp and host.cpp.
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

nlohmann::json to_json(const py::handle& value, const std::string& where) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::int_>(value)) return value.cast<std::int64_t>();
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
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
