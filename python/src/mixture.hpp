#pragma once
/// \file mixture.hpp
/// The Python `Mixture`: a fitted (or given) inklearn::Mixture and, when it came from
/// fit_mixture, what the fit reported.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/core/kinds/mixture_model.hpp"
#include "inklearn/core/mixture.hpp"

namespace inklearn::python {

struct PyMixture {
  Mixture mixture;
  bool fitted = false;  ///< the fields below are set (it came from fit_mixture)
  std::string plugin;   ///< "id@version"
  /// The plugin instance that fitted it (keeps its library, hence its parameter table, loaded)
  /// and the parameters as given; resolved (defaults filled) only when asked for, so that a fit
  /// pays for one parameter validation, the one in PluginRegistry::create.
  std::shared_ptr<const MixtureModel> model;
  nlohmann::json given = nlohmann::json::object();
  std::uint64_t seed = 0;
  FitResult fit;  ///< trace, iterations, convergence, seconds, axes of the training samples, details
};

}  // namespace inklearn::python
