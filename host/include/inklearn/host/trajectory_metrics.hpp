#pragma once
/// \file trajectory_metrics.hpp
/// Distances between sampled trajectories (rows = samples, columns = dimensions), used by the
/// pipelines' metrics.json.
#include <vector>

#include <Eigen/Core>

namespace inklearn::host {

/// Root-mean-square Euclidean distance between corresponding rows:
/// sqrt(1/N sum_i ||a_i - b_i||^2). \throws DataError when the shapes differ or are empty.
double rmse(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

/// Dynamic time warping with Euclidean point cost, steps (1,0), (0,1), (1,1).
struct DtwResult {
  double distance = 0.0;   ///< accumulated cost along the optimal warping path
  int path_length = 0;     ///< number of aligned pairs on that path (max(N,M) .. N+M-1)
  double mean_cost = 0.0;  ///< distance / path_length (same unit as the data)
};
/// O(N M) time, O(M) memory. \throws DataError when either is empty or the columns differ.
DtwResult dtw(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

/// Linear interpolation of `values` (rows sampled at strictly increasing `time`) at `at`,
/// holding the first/last row outside the time range.
/// \throws DataError when sizes differ, `time` is empty or not increasing.
Eigen::MatrixXd interpolate(const Eigen::VectorXd& time, const Eigen::MatrixXd& values, const Eigen::VectorXd& at);

/// Fraction of the rows of `points` whose Mahalanobis distance to `means.row(i)` under
/// `covariances[i]` is at most `n_sigma`. \throws DataError on mismatched sizes or a covariance
/// that is not positive definite.
double tube_fraction(const Eigen::MatrixXd& points, const Eigen::MatrixXd& means,
                     const std::vector<Eigen::MatrixXd>& covariances, double n_sigma);

}  // namespace inklearn::host
