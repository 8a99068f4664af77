#pragma once
/// \file join.hpp
/// Strokes from the skeleton graph: junctions joined by a branch shorter than a stroke width (the
/// two T-junctions thinning makes of one crossing) are merged into one; at each junction the
/// branch ends are paired by direction continuity (the pair that goes most nearly straight
/// through, within an angle threshold, first), then short end branches (the head where a stroke
/// starts, a hook where it ends) are joined to what is left at a wider angle or as a hook; at a
/// crossing (four or more ends) the last two ends left are joined at a wider angle still (the
/// second stroke through it). Paired branches are chained into one stroke.
#include <vector>

#include <opencv2/core.hpp>

#include "graph.hpp"

namespace inklearn::skeleton {

struct JoinOptions {
  double max_turn_deg = 35.0;    ///< largest turn through a junction for two branches to be joined
  double skip = 3.0;             ///< px of a branch next to a junction left out of its tangent
  double span = 8.0;             ///< px of the branch over which the tangent is measured
  double merge_length = 0.0;     ///< junction-to-junction branches of at most this many px are merged
  double short_branch = 0.0;     ///< junction-to-end branches of at most this many px are heads or hooks
  double short_turn_deg = 65.0;  ///< largest turn for joining a short branch (after the straight pairs)
  double cross_turn_deg = 60.0;  ///< largest turn for the last two ends of a crossing (4+ ends)
};

/// Unit direction of `pixels` leaving its first pixel: from pixel `skip` to pixel skip + span
/// (shortened to fit the chain; (0, 0) for a single pixel).
cv::Point2d leaving_direction(const std::vector<cv::Point>& pixels, double skip, double span);

/// A stroke's skeleton chain and where it passes through junctions.
struct Chain {
  std::vector<cv::Point> pixels;
  std::vector<std::size_t> joins;  ///< indices into pixels: the last pixel before each junction crossed
};

/// The strokes (pixel chains, unordered, undirected) of `graph`. Every branch but the merged
/// junction-to-junction ones is in exactly one stroke (a chain crossing a merged junction jumps
/// across it); an isolated node becomes a stroke of one pixel.
std::vector<Chain> join_branches(const Graph& graph, const JoinOptions& options);

}  // namespace inklearn::skeleton
