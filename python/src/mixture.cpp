/// \file mixture.cpp
/// `Mixture` and `fit_mixture`: any mixture-model plugin on a numpy sample matrix.
#include "mixture.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <Eigen/Cholesky>

#include "common.hpp"
#include "inklearn/core/curve_axis.hpp"
#include "inklearn/core/errors.hpp"

namespace inklearn::python {
namespace {

/// The most numbers sample() returns in one call (n_samples x D).
constexpr long long kMaxSampleValues = 100'000'000;

template <class F>
Eigen::VectorXd per_component(const Mixture& m, F&& field) {
  Eigen::VectorXd out(m.size());
  for (int k = 0; k < m.size(); ++k) out[k] = field(m[k]);
  return out;
}

std::vector<Eigen::MatrixXd> rotations(const Mixture& m) {
  std::vector<Eigen::MatrixXd> out;
  for (const auto& c : m.components()) out.emplace_back(c.rotation);
  return out;
}

// One draw from component c: a Gaussian for LINEAR; for CURVED the generative reading of the
// curved-axis density (method.md §2.3): arc length s ~ N(0, sigma1) from the vertex along the
// parabola, signed offset d ~ N(0, sigma2) along its normal there, mapped back by x = T + Q^T y.
Eigen::VectorXd draw(const Component& c, const Eigen::MatrixXd& chol, std::mt19937_64& gen) {
  std::normal_distribution<double> normal;
  if (c.type == AxisType::kLinear) {
    Eigen::VectorXd z(c.mean.size());
    for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = normal(gen);
    return c.mean + chol * z;
  }
  const double s = std::sqrt(c.sigma1) * normal(gen), d = std::sqrt(c.sigma2) * normal(gen);
  const double z = curve::abscissa_at_arc_length(c.curvature, s);
  const Eigen::Vector2d tangent = Eigen::Vector2d(1.0, 2.0 * c.curvature * z).normalized();
  const Eigen::Vector2d y =
      Eigen::Vector2d(z, c.curvature * z * z + c.offset) + d * Eigen::Vector2d(-tangent[1], tangent[0]);
  return c.translation + c.rotation.transpose() * y;
}

// n samples sorted by component (as scikit-learn's sample()), and their components.
std::pair<Eigen::MatrixXd, Eigen::VectorXi> sample(const Mixture& m, Eigen::Index n, std::uint64_t seed) {
  if (n < 1) throw DataError("sample: n_samples must be at least 1, got " + std::to_string(n));
  std::mt19937_64 gen(seed);
  std::vector<double> weights;
  for (const auto& c : m.components()) weights.push_back(c.weight);
  std::discrete_distribution<int> pick(weights.begin(), weights.end());
  std::vector<Eigen::Index> counts(weights.size(), 0);
  for (Eigen::Index i = 0; i < n; ++i) ++counts[static_cast<std::size_t>(pick(gen))];
  Eigen::MatrixXd x(n, m.dim());
  Eigen::VectorXi label(n);
  Eigen::Index row = 0;
  for (int k = 0; k < m.size(); ++k) {
    const Component& c = m[k];
    Eigen::MatrixXd chol;
    if (c.type == AxisType::kLinear) chol = Eigen::LLT<Eigen::MatrixXd>(c.covariance).matrixL();
    for (Eigen::Index i = 0; i < counts[static_cast<std::size_t>(k)]; ++i, ++row) {
      x.row(row) = draw(c, chol, gen).transpose();
      label[row] = k;
    }
  }
  return {std::move(x), std::move(label)};
}

PyMixture from_gaussians(const Eigen::VectorXd& weights, const Eigen::MatrixXd& means,
                         const py::array_t<double, py::array::forcecast>& covariances) {
  const auto k = weights.size(), d = means.cols();
  if (d < 1)
    throw DataError("Mixture: means has 0 columns; a mixture needs at least 1 dimension (means (K, D) with D >= 1)");
  if (means.rows() != k || covariances.ndim() != 3 || covariances.shape(0) != k || covariances.shape(1) != d ||
      covariances.shape(2) != d)
    throw DataError("Mixture: expected weights (K,), means (K, D) and covariances (K, D, D), got K = " +
                    std::to_string(k) + ", means " + std::to_string(means.rows()) + " x " + std::to_string(d));
  const auto cov = covariances.unchecked<3>();
  std::vector<Component> comps;
  for (Eigen::Index i = 0; i < k; ++i) {
    Eigen::MatrixXd c(d, d);
    for (Eigen::Index r = 0; r < d; ++r)
      for (Eigen::Index s = 0; s < d; ++s) c(r, s) = cov(i, r, s);
    comps.push_back(Mixture::linear_component(weights[i], means.row(i).transpose(), c));
  }
  PyMixture out;
  out.mixture = Mixture(static_cast<int>(d), std::move(comps));
  out.mixture.validate();
  return out;
}

PyMixture from_document(const py::object& doc) {
  if (!py::isinstance<py::dict>(doc) && !py::isinstance<py::str>(doc))
    throw py::type_error("Mixture.from_json: document must be a dict (a mixture or fit-result document) or a str "
                         "(its JSON text), got " +
                         py::str(doc.get_type().attr("__name__")).cast<std::string>());
  nlohmann::json j = py::isinstance<py::str>(doc) ? nlohmann::json::parse(doc.cast<std::string>(), nullptr, false)
                                                  : to_json(doc, "mixture");
  if (j.is_discarded()) throw DataError("Mixture.from_json: the text is not JSON");
  if (!j.is_object())
    throw DataError(std::string("Mixture.from_json: expected a JSON object (a mixture document), got ") +
                    j.type_name());
  const auto format = j.find("format");
  if (j.contains("mixture") && format != j.end() && *format == "inklearn.fit-result") j = j["mixture"];
  if (!j.is_object())
    throw DataError(std::string("Mixture.from_json: expected the mixture to be a JSON object, got ") + j.type_name());
  PyMixture out;
  out.mixture = Mixture::from_json(j);
  if (out.mixture.dim() < 1) throw DataError("Mixture.from_json: the mixture has 0 dimensions; it needs at least 1");
  out.mixture.validate();
  return out;
}

void check_dim(const Mixture& m, const Eigen::Ref<const Eigen::MatrixXd>& x) {
  if (x.cols() != m.dim())
    throw DataError("X has " + std::to_string(x.cols()) + " features but the mixture is " + std::to_string(m.dim()) +
                    "-D");
  if (!x.allFinite()) throw DataError("X contains NaN or infinity");
}

// m.method(X) with the GIL released.
template <class F>
auto evaluate(const PyMixture& self, const py::handle& x, F&& f) {
  const SampleMatrix samples(x, "X");
  const py::gil_scoped_release release;
  check_dim(self.mixture, samples.matrix());
  return f(self.mixture, samples.matrix());
}

PyMixture fit_mixture(const std::string& plugin, const py::handle& x, const py::handle& seed_value,
                      const py::object& params, const py::kwargs& kwargs) {
  const std::uint64_t seed = seed_arg(seed_value, "seed");
  nlohmann::json values = params.is_none() ? nlohmann::json::object() : to_json(params, "params");
  if (!values.is_object()) throw ConfigError("params: expected a dict of plugin parameters");
  values.update(kwargs_json(kwargs));
  const SampleMatrix samples(x, "X");
  const auto reg = registry();
  PyMixture out;
  {
    const py::gil_scoped_release release;
    const auto model = reg->create_as<MixtureModel>(plugin, values);
    out.fit = model->fit(samples.matrix(), RunContext{seed, nullptr});
    out.plugin = model->label();
    out.model = model;
  }
  out.given = std::move(values);
  out.mixture = std::move(out.fit.mixture);
  out.fit.mixture = Mixture();
  out.fitted = true;
  out.seed = seed;
  return out;
}

const FitResult& fit_of(const PyMixture& m) {
  if (!m.fitted) throw ConfigError("this Mixture was not fitted by fit_mixture, so it has no fit record");
  return m.fit;
}

void bind_fit_record(py::class_<PyMixture>& c) {
  c.def_property_readonly("fitted", [](const PyMixture& m) { return m.fitted; })
      .def_property_readonly("plugin", [](const PyMixture& m) { return m.plugin; })
      .def_property_readonly("params",
                             [](const PyMixture& m) {
                               fit_of(m);
                               const PluginDescriptor* d = m.model->descriptor();
                               return to_python(Params::resolve(ParamTable{d->params, d->n_params}, m.given).json());
                             })
      .def_property_readonly("seed", [](const PyMixture& m) { return m.seed; })
      .def_property_readonly("n_iter", [](const PyMixture& m) { return fit_of(m).iterations; })
      .def_property_readonly("converged", [](const PyMixture& m) { return fit_of(m).converged; })
      .def_property_readonly("seconds", [](const PyMixture& m) { return fit_of(m).seconds; })
      .def_property_readonly("log_likelihood_trace",
                             [](const PyMixture& m) {
                               const auto& t = fit_of(m).log_likelihood_trace;
                               return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(t.data(), t.size()));
                             })
      .def_property_readonly("details", [](const PyMixture& m) { return to_python(fit_of(m).details); })
      .def_property_readonly("training_axes", [](const PyMixture& m) {
        const auto& a = fit_of(m).axes;
        return py::make_tuple(a.component, a.l1, a.l2);
      });
}

// The mixture's size and parameters (per component, and the number of free ones).
void bind_parameters(py::class_<PyMixture>& c) {
  c.def_property_readonly("n_components", [](const PyMixture& s) { return s.mixture.size(); })
      .def_property_readonly("dim", [](const PyMixture& s) { return s.mixture.dim(); })
      .def_property_readonly(
          "weights", [](const PyMixture& s) { return per_component(s.mixture, [](auto& k) { return k.weight; }); })
      .def_property_readonly("means",
                             [](const PyMixture& s) {
                               Eigen::MatrixXd out(s.mixture.size(), s.mixture.dim());
                               for (int k = 0; k < s.mixture.size(); ++k) out.row(k) = s.mixture[k].mean.transpose();
                               return out;
                             })
      .def_property_readonly("covariances",
                             [](const PyMixture& s) {
                               std::vector<Eigen::MatrixXd> cov;
                               for (const auto& k : s.mixture.components()) cov.push_back(k.covariance);
                               return stack(cov, s.mixture.dim(), s.mixture.dim());
                             })
      .def_property_readonly("types",
                             [](const PyMixture& s) {
                               std::vector<std::string> out;
                               for (const auto& k : s.mixture.components())
                                 out.emplace_back(k.type == AxisType::kCurved ? "curved" : "linear");
                               return out;
                             })
      .def_property_readonly("translations",
                             [](const PyMixture& s) {
                               Eigen::MatrixXd out(s.mixture.size(), 2);
                               for (int k = 0; k < s.mixture.size(); ++k)
                                 out.row(k) = s.mixture[k].translation.transpose();
                               return out;
                             })
      .def_property_readonly("rotations", [](const PyMixture& s) { return stack(rotations(s.mixture), 2, 2); })
      .def_property_readonly(
          "curvatures",
          [](const PyMixture& s) { return per_component(s.mixture, [](auto& k) { return k.curvature; }); })
      .def_property_readonly(
          "offsets", [](const PyMixture& s) { return per_component(s.mixture, [](auto& k) { return k.offset; }); })
      .def_property_readonly(
          "sigma1", [](const PyMixture& s) { return per_component(s.mixture, [](auto& k) { return k.sigma1; }); })
      .def_property_readonly(
          "sigma2", [](const PyMixture& s) { return per_component(s.mixture, [](auto& k) { return k.sigma2; }); })
      .def_property_readonly("free_parameters", [](const PyMixture& s) { return s.mixture.free_parameters(); });
}

// The mixture's functions of a sample matrix, and sampling.
void bind_evaluation(py::class_<PyMixture>& c) {
  c.def(
       "log_likelihood",
       [](const PyMixture& s, py::handle x) {
         return evaluate(s, x, [](const Mixture& mx, const auto& X) { return mx.log_likelihood(X); });
       },
       py::arg("X"), "Sum over the rows of X of log p(x).")
      .def(
          "score_samples",
          [](const PyMixture& s, py::handle x) {
            return evaluate(s, x, [](const Mixture& mx, const auto& X) { return mx.log_density(X); });
          },
          py::arg("X"), "log p(x) of each row of X.")
      .def(
          "responsibilities",
          [](const PyMixture& s, py::handle x) {
            return evaluate(s, x, [](const Mixture& mx, const auto& X) { return mx.responsibilities(X); });
          },
          py::arg("X"), "(N, K) posterior probabilities of the components.")
      .def(
          "bic",
          [](const PyMixture& s, py::handle x) {
            return evaluate(s, x, [](const Mixture& mx, const auto& X) { return mx.bic(X); });
          },
          py::arg("X"), "-2 log L + p log N.")
      .def(
          "axes",
          [](const PyMixture& s, py::handle x) {
            const AxisCoordinates a =
                evaluate(s, x, [](const Mixture& mx, const auto& X) { return mx.axis_coordinates(X); });
            return py::make_tuple(a.component, a.l1, a.l2);
          },
          py::arg("X"), "(component, L1, L2) of each row: its component, position along and distance to that axis.")
      .def(
          "sample",
          [](const PyMixture& s, const py::handle& n_value, const py::handle& seed_value) {
            // At most kMaxSampleValues numbers (800 MB) at once: far beyond that sample() would
            // run for hours before failing to allocate.
            const long long d = std::max(1, s.mixture.dim());
            const Eigen::Index n = int_arg(n_value, "sample: n_samples", 1, kMaxSampleValues / d);
            const std::uint64_t seed = seed_arg(seed_value, "sample: seed");
            const py::gil_scoped_release release;
            return sample(s.mixture, n, seed);
          },
          py::arg("n_samples") = 1, py::arg("seed") = 1, "(X, labels): n samples sorted by component.");
}

}  // namespace

void bind_mixture(py::module_& m) {
  py::class_<PyMixture> c(m, "Mixture",
                          "A finite mixture of linear (Gaussian) and curved-axis components (docs/formats.md).");
  c.def(py::init(&from_gaussians), py::arg("weights"), py::arg("means"), py::arg("covariances"),
        "A mixture of Gaussians from weights (K,), means (K, D) and covariances (K, D, D).")
      .def_static("from_json", &from_document, py::arg("document"),
                  "From a mixture document (dict or JSON text), or a fit-result document (mixture.json).")
      .def(
          "to_json", [](const PyMixture& s) { return to_python(s.mixture.to_json()); },
          "The mixture document (docs/formats.md) as a dict.");
  bind_parameters(c);
  bind_evaluation(c);
  c.def("__repr__", [](const PyMixture& s) {
    return "<inklearn.Mixture " + std::to_string(s.mixture.size()) + " components, " + std::to_string(s.mixture.dim()) +
           "-D" + (s.fitted ? ", fitted by " + s.plugin : std::string()) + ">";
  });
  bind_fit_record(c);
  m.def("fit_mixture", &fit_mixture, py::arg("plugin"), py::arg("X"), py::kw_only(), py::arg("seed") = 1,
        py::arg("params") = py::none(),
        "Fits mixture-model plugin `plugin` on the rows of X; keyword arguments are its parameters "
        "(see describe(plugin)), `seed` is the run seed (the CLI's --seed). Returns a Mixture.");
}

}  // namespace inklearn::python
