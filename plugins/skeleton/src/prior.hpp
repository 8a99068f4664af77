#pragma once
/// \file prior.hpp
/// Order and direction of skeleton strokes from a prior (the character's hanzi-writer-data
/// entry): the prior's medians are fitted to the ink by their outlines' bounding box, every
/// skeleton chain is matched to a median (minimum total DTW distance, either direction;
/// Hungarian assignment), chains left over that lie along a matched median next to its chain are
/// joined to it (a hook split off at a corner), and the strokes are put in the prior's order and
/// turned to run the way their median runs. See README.md ("With a prior").
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace inklearn::skeleton {

/// The prior's medians in the sample frame (u = column, v = row) of the ink, fitted to the ink's
/// bounding box by the bounding box of the prior's outlines. \throws DataError (naming `source`)
/// for stroke data that is not a hanzi-writer-data document.
std::vector<std::vector<cv::Point2d>> fit_prior_medians(const nlohmann::json& stroke_data, const cv::Mat& ink,
                                                        const std::string& source);

/// `chains` (pixel chains of the skeleton, in any order) reordered, reversed and joined by the
/// medians. `join_gap`: largest distance (px) between the ends of a leftover chain and of the
/// matched chain it is joined to. Chains matched to no median and joined to none keep their
/// place after the median nearest to them.
std::vector<std::vector<cv::Point>> order_by_prior(std::vector<std::vector<cv::Point>> chains,
                                                   const std::vector<std::vector<cv::Point2d>>& medians,
                                                   double join_gap);

}  // namespace inklearn::skeleton
