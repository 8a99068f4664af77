#pragma once
/// \file rules.hpp
/// The writing rules of method.md §1 for strokes found without stroke data: the direction of a
/// stroke and the order of the strokes.
#include <vector>

#include <opencv2/core.hpp>

namespace inklearn::skeleton {

/// True when `chain` (its start to its end) should be reversed: a stroke runs left to right
/// (+u) when its end-to-end displacement is mostly horizontal (|du| >= |dv|), else top to bottom
/// (+v).
bool should_reverse(const std::vector<cv::Point>& chain);

/// Writing order: indices of `chains` sorted top to bottom by the top of their bounding box and
/// left to right by its left edge where two tops lie within `row_tolerance` px of each other.
std::vector<std::size_t> writing_order(const std::vector<std::vector<cv::Point>>& chains, double row_tolerance);

}  // namespace inklearn::skeleton
