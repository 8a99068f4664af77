/// \file regression.cpp
/// `regress`: any regressor plugin (gmr, fgmr, ...) conditioning a mixture on some dimensions.
#include <algorithm>
#include <optional>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "common.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/regressor.hpp"
#include "mixture.hpp"

namespace inklearn::python {
namespace {

std::vector<double> field(const py::dict& d, const char* key) {
  if (!d.contains(key)) throw ConfigError(std::string("timeline: missing key '") + key + "'");
  return d[key].cast<std::vector<double>>();
}

// The per-component time line fgmr needs, from a dict with the fields of ComponentTimeline.
ComponentTimeline timeline_from(const py::dict& d) {
  ComponentTimeline t;
  if (!d.contains("order")) throw ConfigError("timeline: missing key 'order'");
  t.order = d["order"].cast<std::vector<int>>();
  t.start = field(d, "start");
  t.span = field(d, "span");
  t.l1_origin = field(d, "l1_origin");
  t.direction = field(d, "direction");
  t.time_mean = field(d, "time_mean");
  t.time_var = field(d, "time_var");
  return t;
}

py::tuple regress(const std::string& plugin, const PyMixture& model, const py::array_t<double, py::array::forcecast>& t,
                  std::optional<std::vector<int>> input_dims, std::optional<std::vector<int>> output_dims,
                  const std::optional<py::dict>& timeline, const py::kwargs& kwargs) {
  RegressionQuery q;
  q.model = &model.mixture;
  q.input_dims = input_dims.value_or(std::vector<int>{0});
  if (output_dims) {
    q.output_dims = *output_dims;
  } else {
    for (int d = 0; d < model.mixture.dim(); ++d)
      if (std::find(q.input_dims.begin(), q.input_dims.end(), d) == q.input_dims.end()) q.output_dims.push_back(d);
  }
  q.inputs = matrix_from(t, "t");
  if (q.inputs.cols() != static_cast<Eigen::Index>(q.input_dims.size()))
    throw DataError("t has " + std::to_string(q.inputs.cols()) + " columns but there are " +
                    std::to_string(q.input_dims.size()) + " input dimensions");
  ComponentTimeline tl;
  if (timeline) {
    tl = timeline_from(*timeline);
    q.timeline = &tl;
  }
  const nlohmann::json params = kwargs_json(kwargs);
  const auto reg = registry();
  RegressionResult r;
  {
    const py::gil_scoped_release release;
    r = reg->create_as<Regressor>(plugin, params)->predict(q);
  }
  const auto out = static_cast<Eigen::Index>(q.output_dims.size());
  return py::make_tuple(r.mean, stack(r.covariance, out, out));
}

}  // namespace

void bind_regression(py::module_& m) {
  m.def("regress", &regress, py::arg("plugin"), py::arg("mixture"), py::arg("t"), py::kw_only(),
        py::arg("input_dims") = py::none(), py::arg("output_dims") = py::none(), py::arg("timeline") = py::none(),
        "Regressor plugin `plugin` on `mixture` at the queries `t` (Q values, or Q x |input_dims|); "
        "input_dims defaults to [0], output_dims to the other dimensions; `timeline` (a dict of the "
        "ComponentTimeline fields) is for regressors along component axes (fgmr); keyword "
        "arguments are the plugin's parameters. Returns (mean (Q, O), covariance (Q, O, O)).");
}

}  // namespace inklearn::python
