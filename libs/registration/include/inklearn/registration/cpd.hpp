#pragma once
/// \file cpd.hpp
/// Coherent point drift (Myronenko & Song, "Point set registration: coherent point drift",
/// TPAMI 2010) for 2-D point sets: the moving set Y (M x 2, the GMM centroids) is registered to
/// the fixed set X (N x 2, the data) by EM. Affine CPD follows the paper's Fig. 3; non-rigid CPD
/// restricts the displacement field to Gaussians centred on K control points (a Nyström-style
/// low-rank form of the paper's Fig. 4: v(p) = sum_k exp(-|p - c_k|^2 / (2 beta^2)) w_k with the
/// regulariser lambda/2 tr(W^T G_CC W)), restricted further to the leading eigenvectors of G_CC
/// (a low-rank kernel), so each M-step is an r x r solve (r <= K) instead of M x M.
/// Coordinates are whatever the caller uses; beta is in the same unit.
#include <Eigen/Core>

namespace inklearn::registration {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 2>;

/// Options shared by both variants.
struct CpdOptions {
  double outlier_weight = 0.1;  ///< w of the uniform outlier component, in [0, 1)
  int max_iterations = 40;
  double tolerance = 1e-3;   ///< stop when sigma^2 changes by less than this fraction
  double sigma2_min = 1e-8;  ///< floor of sigma^2 (same unit squared as the points)
};

/// p -> a p + t.
struct AffineMap {
  Eigen::Matrix2d a = Eigen::Matrix2d::Identity();
  Eigen::Vector2d t = Eigen::Vector2d::Zero();

  Points apply(const Points& p) const;
  AffineMap then(const AffineMap& next) const;  ///< next o this
};

struct AffineResult {
  AffineMap map;
  double sigma2 = 0;
  int iterations = 0;
};

/// The initial sigma^2 of the paper: sum over all pairs of |x_n - y_m|^2 / (2 M N).
double initial_sigma2(const Points& x, const Points& y);

/// Affine CPD of `y` to `x`, starting from y itself (compose a start map before calling).
/// `sigma2` <= 0 means initial_sigma2(x, y). \throws DataError for empty sets or bad options.
AffineResult affine_cpd(const Points& x, const Points& y, const CpdOptions& options, double sigma2 = 0);

/// A smooth displacement field: p -> p + sum_k g(p, c_k) w_k, g(p, c) = exp(-|p-c|^2/(2 beta^2)).
struct GaussianField {
  Points control;                                    ///< K x 2 control points
  Eigen::Matrix<double, Eigen::Dynamic, 2> weights;  ///< K x 2 coefficients w_k
  double beta = 1;

  Points apply(const Points& p) const;
};

struct NonrigidOptions {
  CpdOptions cpd;
  double beta = 0.1;    ///< kernel width (unit of the points)
  double lambda = 2.0;  ///< smoothness weight of the regulariser
  /// Eigenvectors of G_CC whose eigenvalue is below this share of the largest are dropped.
  double rank_tolerance = 1e-3;
};

struct NonrigidResult {
  GaussianField field;
  double sigma2 = 0;
  int iterations = 0;
};

/// Non-rigid CPD of `y` to `x` with the displacement field spanned by Gaussians on `control`
/// (K x 2, K >= 1; e.g. a subset of y). `sigma2` <= 0 means initial_sigma2(x, y).
/// \throws DataError for empty sets or bad options.
NonrigidResult nonrigid_cpd(const Points& x, const Points& y, const Points& control, const NonrigidOptions& options,
                            double sigma2 = 0);

/// Up to `count` rows of `p` chosen by farthest-point sampling from its first row (all rows when
/// p has no more than `count`).
Points farthest_points(const Points& p, int count);

}  // namespace inklearn::registration
