#pragma once
// Ceres refinement of one curved component's axis: robust orthogonal distances of its weighted
// samples to the parabola, over (c, rotation angle, vertex position).
#include <Eigen/Core>

#include "inklearn/core/curve_axis.hpp"
#include "inklearn/core/mixture.hpp"

namespace inklearn::fgmm_ceres {

enum class Loss : int { kHuber = 0, kCauchy = 1 };

struct RefineOptions {
  Loss loss = Loss::kHuber;
  double loss_scale = 1.0;  ///< px: residuals beyond it are down-weighted
  int max_iterations = 50;  ///< Levenberg-Marquardt iterations
  double max_kappa = 1.0;   ///< bound on |c| 2 sqrt(sigma1): the arc's sagitta / half-length over +-1 sigma
};

/// Returns `k` with a refined axis (c, Q, T, b; variances and weight untouched, derived fields
/// recomputed). Samples with weight w[n] > 0 take part, each with its weight. Optimised: c
/// (bounded by max_kappa), the rotation angle, and the vertex V = T + Q^T [0, b] moved along the
/// initial normal only (the (T, b) gauge freedom is removed and the arc origin kept); afterwards T
/// is put back on the symmetry axis at the weighted mean's height.
Component refine_axis(const Component& k, const Eigen::Ref<const Eigen::MatrixXd>& X,
                      const Eigen::Ref<const Eigen::VectorXd>& w, const RefineOptions& options);

}  // namespace inklearn::fgmm_ceres
