#pragma once
/// \file kinds/mixture_model.hpp
/// Slot "mixture-model": fits a Mixture to an N x D sample matrix (GMM, AcaGMM, FGMM, ...).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "inklearn/core/mixture.hpp"
#include "inklearn/core/plugin.hpp"
#include "inklearn/core/progress.hpp"

namespace inklearn {

/// The outcome of one fit.
struct FitResult {
  Mixture mixture;                                    ///< the returned (best-likelihood) parameters
  std::vector<double> log_likelihood_trace;           ///< total log-likelihood after each iteration
  int iterations = 0;                                 ///< EM iterations run (all restarts/K candidates: the chosen one)
  bool converged = false;                             ///< relative logL change fell below tol before max_iter
  double seconds = 0.0;                               ///< wall time of the whole fit (set by core)
  AxisCoordinates axes;                               ///< per-sample component, L1, L2 (filled by core if empty)
  nlohmann::json details = nlohmann::json::object();  ///< plugin-specific extras (e.g. BIC per K)
};

/// Every mixture plugin declares at least these parameters, with these meanings:
/// `components` (integer >= 1, or "auto": BIC over a range), `max_iter`, `tol` (relative
/// log-likelihood change), `seed` (0 = use the run seed), `reg_covar` (added to covariances).
class INKLEARN_CORE_EXPORT MixtureModel : public Plugin {
 public:
  ~MixtureModel() override;
  PluginKind kind() const final { return PluginKind::kMixtureModel; }

  /// Fits the model. Checks the input (non-empty, finite, N >= 1) before calling the plugin,
  /// and the result after (Mixture::validate); fills `seconds` and `axes`.
  /// \throws DataError on bad input, AlgorithmError when the fit fails.
  FitResult fit(const Eigen::Ref<const Eigen::MatrixXd>& samples, const RunContext& ctx);

 protected:
  virtual FitResult do_fit(const Eigen::Ref<const Eigen::MatrixXd>& samples, const RunContext& ctx) = 0;
};

}  // namespace inklearn
