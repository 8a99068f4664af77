#pragma once
/// \file mixture.hpp
/// The Python `Mixture`: a fitted (or given) inklearn::Mixture and, when it came from
/// fit_mixture, what the fit reported.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "inklearn/core/kinds/mixture_model.hpp"
#include "inklearn/core/mixture.hpp"

namespace inklearn::python {

struct PyMixture {
  Mixture mixture;
  bool fitted = false;                               ///< the fields below are set (it came from fit_mixture)
  std::string plugin;                                ///< "id@version"
  nlohmann::json params = nlohmann::json::object();  ///< resolved plugin parameters
  std::uint64_t seed = 0;
  FitResult fit;  ///< trace, iterations, convergence, seconds, axes of the training samples, details
};

}  // namespace inklearn::python
