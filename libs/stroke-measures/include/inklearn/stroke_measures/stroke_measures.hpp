#pragma once
/// \file stroke_measures.hpp
/// Measures of a stroke's trajectory against a reference median, all on 2-D polylines (M x 2
/// matrices, one point per row, in pixels): uniform resampling by arc length, the mean-cost
/// dynamic time warping distance, the discrete Frechet distance, the symmetric Hausdorff distance,
/// total turning per unit length, a direction test by end points, and the minimum-cost
/// assignment of strokes to medians (Hungarian method). Pure C++ and Eigen.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace inklearn::stroke_measures {

using Polyline = Eigen::MatrixXd;  ///< M x 2, one point per row

/// Arc length: the sum of the segment lengths (0 for fewer than 2 points).
double length(const Polyline& p);

/// Points at equal arc-length spacing along `p`, both end points kept: ceil(length / spacing) + 1
/// points (2 at least; a polyline of zero length gives its first point twice).
/// \throws DataError for an empty polyline, a column count other than 2 or spacing <= 0.
Polyline resample(const Polyline& p, double spacing);

/// Dynamic time warping with Euclidean point cost and steps (1,0), (0,1), (1,1): the accumulated
/// cost along the optimal warping path divided by the path's number of pairs (a mean distance,
/// px). Resample both polylines at the same spacing first to make it independent of sampling.
/// \throws DataError for an empty polyline or mismatched columns.
double dtw_mean(const Polyline& a, const Polyline& b);

/// Discrete Frechet distance (Eiter & Mannila 1994): the smallest, over monotone couplings of
/// the two point sequences, of the largest distance of a coupled pair. \throws as dtw_mean().
double discrete_frechet(const Polyline& a, const Polyline& b);

/// Symmetric Hausdorff distance between the point sets. \throws as dtw_mean().
double hausdorff(const Polyline& a, const Polyline& b);

/// Sum of the absolute turning angles (rad) at the interior vertices of `p`, skipping segments
/// shorter than 1e-9.
double total_turning(const Polyline& p);

/// Total turning per 100 px of arc length after resampling `p` at `spacing` px (rad / 100 px):
/// 0 for a straight line, 100 / r for a circle of radius r. 0 for a polyline shorter than
/// `spacing`. The spacing sets the scale below which wiggles are not counted.
double turning_per_100px(const Polyline& p, double spacing = 2.0);

/// Whether `a` runs the way `b` does: |a_0 - b_0| + |a_end - b_end| is at most
/// |a_0 - b_end| + |a_end - b_0| (start near start and end near end rather than crossed).
bool same_direction(const Polyline& a, const Polyline& b);

/// `p` in reverse point order.
Polyline reversed(const Polyline& p);

/// The minimum-cost assignment of rows to columns of `cost` (R x C, finite): result[r] is the
/// column of row r, or -1 when there are more rows than columns and row r is left out. Every
/// column gets at most one row. O(n^3), n = max(R, C).
std::vector<int> assign(const Eigen::MatrixXd& cost);

/// The per-axis scale and shift that maps box `from` onto box `to` (a degenerate side maps by
/// shift only): p -> scale .* p + shift.
struct BoxMap {
  Eigen::Vector2d scale = Eigen::Vector2d::Ones();
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();

  static BoxMap fit(const Eigen::AlignedBox2d& from, const Eigen::AlignedBox2d& to);
  Polyline apply(const Polyline& p) const;
};

/// The bounding box of a set of polylines (empty box for none).
Eigen::AlignedBox2d bounds(const std::vector<Polyline>& lines);

}  // namespace inklearn::stroke_measures
