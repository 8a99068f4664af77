#pragma once
/// \file stroke_metrics.hpp
/// Comparing extracted strokes with true ones through their medians (M x 2 polylines in the
/// sample frame, start to end).
///
/// Matching: the symmetric Chamfer distance between two medians is the mean of (the mean distance
/// from points of A, sampled every 0.5 px, to the polyline B) and the same from B to A. Predicted
/// and true strokes are paired one to one by the Hungarian algorithm minimising the summed
/// distance; a pair counts as a match when its distance is below the match threshold.
/// Direction of a match is right when the predicted start and end lie nearer the true start and end
/// than the swapped ones. Order: over all pairs of matches, the fraction whose predicted order
/// agrees with the true order.
#include <vector>

#include <Eigen/Core>

namespace inklearn::bench {

/// Points every `step` px along the polyline (its vertices' rows), both ends included.
Eigen::MatrixXd densify(const Eigen::MatrixXd& polyline, double step = 0.5);

/// Symmetric Chamfer distance (px) between two polylines.
double chamfer(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

/// Minimum-cost assignment on a rows x cols cost matrix: result[i] = column of row i, or -1 when
/// rows > cols and row i is left out.
std::vector<int> hungarian(const Eigen::MatrixXd& cost);

struct StrokeComparison {
  int n_true = 0;
  int n_pred = 0;
  double mean_chamfer = 0;   ///< over the Hungarian pairs
  double glyph_chamfer = 0;  ///< all predicted medians against all true medians, as point sets
  int matches = 0;           ///< pairs below the threshold
  int direction_right = 0;   ///< of the matches
  int order_pairs = 0;       ///< pairs of matches
  int order_agree = 0;       ///< of those, in the true relative order
};

StrokeComparison compare_strokes(const std::vector<Eigen::MatrixXd>& predicted,
                                 const std::vector<Eigen::MatrixXd>& truth, double match_threshold);

}  // namespace inklearn::bench
