#pragma once
/// \file rules.hpp
/// The writing rules of method.md §1 for strokes found without stroke data: the direction of a
/// stroke and the order of the strokes.
#include <vector>

#include <opencv2/core.hpp>

namespace inklearn::skeleton {

/// True when `chain` (its start to its end) should be reversed: a stroke runs left to right
/// (+u) when its end-to-end displacement is mostly horizontal (|du| >= |dv|), else top to bottom
/// (+v) (method.md §1). With a `thickness` map (CV_32F, distance to the paper; empty for the plain
/// rule), a mostly horizontal stroke rising to the right by at least 0.3 of its run, which is
/// either a 提 (written up-right) or a flat 撇 (written down-left), starts at its thicker end,
/// where the brush is put down. (Plain horizontals, which rise a little in Kai script and end
/// thick, keep the plain rule.)
bool should_reverse(const std::vector<cv::Point>& chain, const cv::Mat& thickness);

/// Writing order: indices of `chains` sorted top to bottom by the top of their bounding box and
/// left to right by its left edge where two tops lie within `row_tolerance` px of each other
/// (method.md §1). With `crossings`, a mostly horizontal stroke that crosses a mostly vertical one
/// (they pass within 1.5 px of each other at least `margin` px from the ends of both) comes before
/// it (十, 木, 中: 横 before 竖), otherwise keeping that order.
std::vector<std::size_t> writing_order(const std::vector<std::vector<cv::Point>>& chains, double row_tolerance,
                                       bool crossings, double margin);

}  // namespace inklearn::skeleton
