#pragma once
/// \file fit.hpp
/// `inklearn fit`: fit any mixture-model plugin on a plain point set, and the fit-result document
/// (schemas/fit-result.schema.json, docs/formats.md) that it and the pipelines write as mixture.json;
/// with `--figures` also the components figure (2-D points) and the EM trace.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "inklearn/core/loader.hpp"

namespace inklearn::host {

/// The fit-result document of one fit of `plugin` on `samples`: the mixture (Mixture::to_json),
/// its log-likelihood and BIC on `samples`, the plugin's trace, iterations, convergence, time,
/// plugin id/version, resolved params, seed and a description of the data (`source`).
nlohmann::json fit_result_document(const FitResult& fit, const MixtureModel& plugin, const nlohmann::json& params,
                                   std::uint64_t seed, const Eigen::MatrixXd& samples, const std::string& source);

struct FitOptions {
  std::string plugin_id;
  std::filesystem::path data;                        ///< the point CSV
  nlohmann::json params = nlohmann::json::object();  ///< from --param key=value
  std::filesystem::path out;
  bool force = false;
  std::uint64_t seed = 1;
  bool figures = false;  ///< also write components.png (2-D points only) and em_trace.png
};

/// What run_fit wrote.
struct FitRun {
  nlohmann::json document;           ///< mixture.json
  std::vector<std::string> figures;  ///< the figure files written into `out`, in order
  std::vector<std::string> notes;    ///< figures left out, and why
};

/// Reads the points, creates the plugin (params checked with where = "--param"), fits, and
/// writes `out/mixture.json` (and with `figures` the figures of plot_mixture.hpp) atomically.
FitRun run_fit(const FitOptions& options, const PluginRegistry& registry, ProgressSink& progress);

}  // namespace inklearn::host
