#pragma once
/// \file kinds/regressor.hpp
/// Slot "regressor": predicts outputs (mean and covariance) for query inputs from a fitted mixture
/// (GMR conditions on any subset of dimensions; FGMR regresses along curved axes).
#include <vector>

#include <Eigen/Core>

#include "inklearn/core/mixture.hpp"
#include "inklearn/core/plugin.hpp"
#include "inklearn/core/types.hpp"

namespace inklearn {

/// What to regress. `inputs` is Q x |input_dims|; the mixture is over all its dimensions.
struct RegressionQuery {
  const Mixture* model = nullptr;               ///< joint mixture (required)
  std::vector<int> input_dims;                  ///< conditioned dimensions, e.g. {0} for t
  std::vector<int> output_dims;                 ///< predicted dimensions, e.g. {1, 2}
  Eigen::MatrixXd inputs;                       ///< Q x |input_dims|
  const ComponentTimeline* timeline = nullptr;  ///< for regressors along component axes
};

/// Per query: mean (Q x |output_dims|) and covariance (|output_dims| square).
struct RegressionResult {
  Eigen::MatrixXd mean;
  std::vector<Eigen::MatrixXd> covariance;
};

class INKLEARN_CORE_EXPORT Regressor : public Plugin {
 public:
  ~Regressor() override;
  PluginKind kind() const final { return PluginKind::kRegressor; }
  /// Checks dims (disjoint, in range, non-empty) and finiteness, then calls the plugin.
  /// \throws ConfigError on bad dims, DataError on bad inputs, AlgorithmError on failure.
  RegressionResult predict(const RegressionQuery& query) const;

 protected:
  virtual RegressionResult do_predict(const RegressionQuery& query) const = 0;
};

}  // namespace inklearn
