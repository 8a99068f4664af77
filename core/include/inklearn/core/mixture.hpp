#pragma once
/// \file mixture.hpp
/// The mixture value type shared by every mixture plugin, the regressors and the pipelines.
/// A component is either LINEAR (an ordinary full-covariance Gaussian in D dimensions) or, in two
/// dimensions, CURVED (an active-curve-axis component: a parabola axis y2 = c*y1^2 + b in the
/// component's PCA frame y = Q (x - T), with variance sigma1 along the axis (arc length) and
/// sigma2 across it; method.md §2.1). The JSON form is documented in docs/formats.md.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "inklearn/core/export.hpp"

namespace inklearn {

enum class AxisType : std::uint8_t { kLinear = 0, kCurved = 1 };

/// One mixture component. Every field is always filled, whatever the type, so that consumers can
/// use the axis of any component:
/// - LINEAR: `mean`/`covariance` define the Gaussian; `translation` = mean, `rotation` rows = the
///   covariance eigenvectors (major first), c = b = 0, sigma1/sigma2 = major/minor eigenvalues
///   (the latter two only for D = 2; for D != 2 the axis fields describe the first two
///   principal directions and are informative only).
/// - CURVED (D = 2): `translation` T, `rotation` Q, `curvature` c, `offset` b, `sigma1`, `sigma2`
///   define the density (method.md §2.3); `mean` = T + Q^T [0, b] (the parabola vertex) and
///   `covariance` = Q^T diag(sigma1, sigma2) Q are the Gaussian it degenerates to when c -> 0.
struct Component {
  double weight = 0.0;
  AxisType type = AxisType::kLinear;
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  double curvature = 0.0;
  double offset = 0.0;
  double sigma1 = 1.0;
  double sigma2 = 1.0;
};

/// Per-sample axis coordinates: the sample's (argmax) component, its signed position along that
/// component's axis (L1: arc length from the vertex for CURVED, projection on the major axis for
/// LINEAR) and its distance to the axis (L2 >= 0). method.md §2.4.6.
struct AxisCoordinates {
  Eigen::VectorXi component;
  Eigen::VectorXd l1;
  Eigen::VectorXd l2;
};

/// A finite mixture over D dimensions. Samples are the rows of an N x D matrix.
class INKLEARN_CORE_EXPORT Mixture {
 public:
  Mixture() = default;
  Mixture(int dim, std::vector<Component> components);

  int dim() const { return dim_; }
  int size() const { return static_cast<int>(components_.size()); }
  const std::vector<Component>& components() const { return components_; }
  std::vector<Component>& components() { return components_; }
  const Component& operator[](int k) const { return components_[static_cast<std::size_t>(k)]; }

  /// N x K matrix of log(weight_k * p_k(x_n)).
  Eigen::MatrixXd log_weighted_densities(const Eigen::Ref<const Eigen::MatrixXd>& X) const;
  /// Per-sample log p(x_n) (log-sum-exp over components).
  Eigen::VectorXd log_density(const Eigen::Ref<const Eigen::MatrixXd>& X) const;
  /// Sum of log p(x_n).
  double log_likelihood(const Eigen::Ref<const Eigen::MatrixXd>& X) const;
  /// N x K posterior probabilities (rows sum to 1).
  Eigen::MatrixXd responsibilities(const Eigen::Ref<const Eigen::MatrixXd>& X) const;
  /// Number of free parameters (for BIC): K-1 weights, per LINEAR component D + D(D+1)/2, per
  /// CURVED component 7 (T: 2, angle: 1, c, b, sigma1, sigma2).
  int free_parameters() const;
  /// Bayesian information criterion: -2 logL + p log N (lower is better).
  double bic(const Eigen::Ref<const Eigen::MatrixXd>& X) const;
  /// Component (argmax posterior), L1 and L2 of each sample (D = 2 uses the full curved-axis
  /// geometry; other D use the first principal line of each component).
  AxisCoordinates axis_coordinates(const Eigen::Ref<const Eigen::MatrixXd>& X) const;

  /// Checks the invariants: K >= 1, weights finite, >= 0 and summing to 1 (1e-9), finite
  /// parameters, symmetric positive-definite covariances, positive sigma1/sigma2.
  /// \throws AlgorithmError naming the component and the broken invariant.
  void validate() const;

  /// Builds a LINEAR component from weight, mean and covariance, filling the axis fields.
  static Component linear_component(double weight, const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance);

  nlohmann::json to_json() const;
  /// \throws DataError on a malformed document.
  static Mixture from_json(const nlohmann::json& j);

 private:
  int dim_ = 0;
  std::vector<Component> components_;
};

}  // namespace inklearn
