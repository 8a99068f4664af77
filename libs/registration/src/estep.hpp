#pragma once
// The E-step of coherent point drift, shared by the affine, non-rigid and per-stroke steps: the
// sums of the posteriors P (M x N) of the GMM centroids Y given the data X, with a uniform
// outlier term. P itself is never stored: each data point's column is formed, normalised and
// folded into the sums in one pass over a buffer of M floats (kept between iterations).
#include <vector>

#include <Eigen/Core>

#include "inklearn/registration/cpd.hpp"

namespace inklearn::registration::detail {

struct Estep {
  Eigen::VectorXd p1;   ///< M: P 1
  Eigen::VectorXd pt1;  ///< N: P^T 1
  Points px;            ///< M x 2: P X
  double np = 0;        ///< sum of P

  /// Fills p1, pt1, px and np for centroids `y`, data `x`, variance `sigma2` and outlier
  /// weight `w`.
  void run(const Points& x, const Points& y, double sigma2, double w);

 private:
  std::vector<float> yu_, yv_, column_, p1_, pxu_, pxv_;
};

/// sigma^2 of the M-step for the transformed centroids `ty`: sum_n pt1_n |x_n|^2
/// - 2 tr(px^T ty) + sum_m p1_m |ty_m|^2, over 2 np; floored at `floor`.
double update_sigma2(const Estep& e, const Points& x, const Points& ty, double floor);

}  // namespace inklearn::registration::detail
