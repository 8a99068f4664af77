#pragma once
// Point sets of the registration: the ink of the image (mask, skeleton samples, stroke width)
// and the prior's medians resampled by arc length. OpenCV stays inside src/.
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "inklearn/core/types.hpp"
#include "inklearn/registration/cpd.hpp"
#include "inklearn/registration/registration.hpp"

namespace inklearn::registration::detail {

struct Ink {
  cv::Mat mask;           ///< CV_8U, 255 on ink
  int count = 0;          ///< ink pixels
  Points skeleton;        ///< skeleton pixel centres (image frame)
  cv::Mat to_ink;         ///< CV_32F, distance of each pixel to the nearest ink pixel
  double half_width = 1;  ///< median distance of skeleton pixels to the paper
};

/// Ink mask, skeleton and stroke width of `image`. The skeleton is thinned on the ink's bounding
/// box only (thinning is the costliest step; at half resolution it cost 0.1 px of median error and
/// saved no measurable time). \throws DataError for an empty image, no ink
/// or an image that is mostly ink (shares in `options`).
Ink analyse_ink(const GrayImage& image, const Options& options);

/// About `target` of the skeleton points: one per occupied cell of a square grid whose cell size
/// makes the count come close to the target.
Points skeleton_points(const Points& skeleton, int width, int height, int target);

/// `polyline` (M x 2) resampled by arc length with at most `spacing` between points; both ends
/// kept.
Eigen::MatrixXd resample(const Eigen::MatrixXd& polyline, double spacing);

struct PriorPoints {
  Points points;
  std::vector<int> stroke;  ///< stroke index of each row
};

/// The medians resampled with one common spacing chosen to give about `target` points (at least
/// 2 per stroke).
PriorPoints prior_points(const std::vector<Eigen::MatrixXd>& medians, int target);

}  // namespace inklearn::registration::detail
