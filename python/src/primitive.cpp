/// \file primitive.cpp
/// `learn_primitive` and `MovementPrimitive`: a movement-primitive plugin (dmp) learnt from one
/// demonstration, reproduced and generalised (new start, goal, duration).
#include <memory>
#include <optional>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "common.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/movement_primitive.hpp"

namespace inklearn::python {
namespace {

/// A learnt primitive; immutable once learnt, so rollouts from several threads are safe.
struct PyPrimitive {
  std::shared_ptr<const MovementPrimitive> plugin;
  nlohmann::json params;
  Eigen::Index dim = 0;
};

PyPrimitive learn(const py::array_t<double, py::array::forcecast>& time,
                  const py::array_t<double, py::array::forcecast>& position, const std::string& plugin,
                  const py::handle& seed_value, const py::kwargs& kwargs) {
  const std::uint64_t seed = seed_arg(seed_value, "seed");
  Trajectory demo;
  const Eigen::MatrixXd t = matrix_from(time, "time");
  if (t.cols() != 1) throw DataError("time: expected a 1-D array of T time stamps");
  demo.time = t.col(0);
  demo.position = matrix_from(position, "position");
  if (demo.position.rows() != demo.time.size())
    throw DataError("position has " + std::to_string(demo.position.rows()) + " rows but time has " +
                    std::to_string(demo.time.size()) + " stamps");
  if (demo.position.cols() < 1)
    throw DataError("position: expected a (T, D) array with D >= 1, got " + std::to_string(demo.position.rows()) +
                    " x 0 (no dimensions)");
  const nlohmann::json params = kwargs_json(kwargs);
  const auto reg = registry();
  PyPrimitive out;
  {
    const py::gil_scoped_release release;
    const auto mp = reg->create_as<MovementPrimitive>(plugin, params);
    const PluginDescriptor* d = mp->descriptor();
    out.params = Params::resolve(ParamTable{d->params, d->n_params}, params).json();
    mp->learn(demo, RunContext{seed, nullptr});
    out.plugin = mp;
  }
  out.dim = demo.position.cols();
  return out;
}

Eigen::VectorXd point(const std::optional<Eigen::VectorXd>& v, Eigen::Index dim, const char* what) {
  if (!v) return {};
  if (v->size() != dim)
    throw DataError(std::string(what) + " has " + std::to_string(v->size()) + " values but the primitive is " +
                    std::to_string(dim) + "-D");
  return *v;
}

py::tuple rollout(const PyPrimitive& p, const std::optional<Eigen::VectorXd>& start,
                  const std::optional<Eigen::VectorXd>& goal, double time_scale, double dt) {
  RolloutSpec spec{point(start, p.dim, "start"), point(goal, p.dim, "goal"), time_scale,
                   finite_arg(dt, "rollout: dt")};
  Trajectory t;
  {
    const py::gil_scoped_release release;
    t = p.plugin->rollout(spec);
  }
  return py::make_tuple(t.time, t.position);
}

}  // namespace

void bind_primitive(py::module_& m) {
  py::class_<PyPrimitive>(m, "MovementPrimitive", "A movement primitive learnt from one demonstration.")
      .def_property_readonly("plugin", [](const PyPrimitive& p) { return p.plugin->label(); })
      .def_property_readonly("params", [](const PyPrimitive& p) { return to_python(p.params); })
      .def_property_readonly("dim", [](const PyPrimitive& p) { return p.dim; })
      .def_property_readonly(
          "parameters", [](const PyPrimitive& p) { return to_python(p.plugin->parameters()); },
          "The learnt parameters (weights, gains, start, goal, duration) as a dict.")
      .def("rollout", &rollout, py::kw_only(), py::arg("start") = py::none(), py::arg("goal") = py::none(),
           py::arg("time_scale") = 1.0, py::arg("dt") = 0.0,
           "Integrates the learnt system: (time (T,), position (T, D)). No start/goal reproduces the "
           "demonstration's; time_scale 2 is twice as slow; dt <= 0 is the demonstration's step.")
      .def(
          "generalise",
          [](const PyPrimitive& p, const Eigen::VectorXd& start, const Eigen::VectorXd& goal, double time_scale) {
            return rollout(p, start, goal, time_scale, 0.0);
          },
          py::arg("start"), py::arg("goal"), py::arg("time_scale") = 1.0,
          "The movement from a new start to a new goal (and duration): rollout with both given.");
  m.def("learn_primitive", &learn, py::arg("time"), py::arg("position"), py::kw_only(), py::arg("plugin") = "dmp",
        py::arg("seed") = 1,
        "Learns movement-primitive plugin `plugin` from one demonstration (time (T,), position (T, D)); "
        "keyword arguments are its parameters. Returns a MovementPrimitive.");
}

}  // namespace inklearn::python
