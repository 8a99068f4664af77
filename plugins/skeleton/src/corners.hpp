#pragma once
/// \file corners.hpp
/// Splitting skeleton chains at corners that no single stroke makes. A Chinese stroke may turn
/// (横折 right then down, 竖折 down then right, 撇折 down-left then right), but a chain that turns
/// any other way at a sharp corner (e.g. around the frame of 口) is two strokes meeting there.
#include <vector>

#include <opencv2/core.hpp>

#include "join.hpp"

namespace inklearn::skeleton {

struct CornerOptions {
  double min_turn_deg = 50.0;  ///< a sharper turn than this is a corner
  double arm = 6.0;            ///< px on each side of a point over which its turn is measured
  double min_piece = 6.0;      ///< no split leaving a piece shorter than this (px): an end curl
  double max_hook = 30.0;      ///< an upward last piece up to this long (px) is a hook (钩)
};

/// True when a stroke may be written going along `d1` then, after a corner, along `d2` (unit
/// vectors, u right, v down): right then down or down-left; down then right; down-left then right
/// or up-right.
bool turn_allowed(const cv::Point2d& d1, const cv::Point2d& d2);

/// True when going along `d1` then along `d2` is a hook (钩) at the end of a stroke: after going
/// down, a flick to the left, up-left or up; after anything, a flick upward.
bool hook_turn(const cv::Point2d& d1, const cv::Point2d& d2);

/// Splits every chain at its corners (local maxima of the turn above min_turn_deg) where
/// turn_allowed() holds in neither direction of travel, the piece on either side is at least
/// min_piece long, neither end piece is a hook (hook_turn() and at most max_hook long), and no
/// junction the chain was joined through lies within min_piece (a join was chosen on purpose;
/// the skeleton kinks inside junctions). A closed chain (first pixel = last) is
/// first opened at its sharpest disallowed corner, if any.
std::vector<std::vector<cv::Point>> split_at_corners(const std::vector<Chain>& chains, const CornerOptions& options);

}  // namespace inklearn::skeleton
