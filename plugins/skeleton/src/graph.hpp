#pragma once
/// \file graph.hpp
/// The graph of a one-pixel-wide skeleton: nodes (end points and junctions) joined by branches
/// (pixel chains). Pixels are joined by m-adjacency (4-neighbours, and diagonal neighbours that
/// share no 4-neighbour on the skeleton), so the corners of 8-connected staircases are not taken
/// for junctions.
#include <vector>

#include <opencv2/core.hpp>

namespace inklearn::skeleton {

struct Node {
  std::vector<cv::Point> pixels;  ///< one pixel for an end point; a cluster for a junction
  bool junction = false;          ///< three or more branches meet here
  cv::Point2d centre;             ///< mean of the pixels
};

struct Branch {
  std::vector<cv::Point> pixels;  ///< from node `from` to node `to`, both end pixels included
  int from = -1;                  ///< node index, or -1 for a closed loop without nodes
  int to = -1;
};

struct Graph {
  std::vector<Node> nodes;
  std::vector<Branch> branches;
  /// Number of branch ends at each node.
  std::vector<int> degree() const;
};

/// The graph of `skeleton` (CV_8UC1, non-zero = skeleton). An isolated pixel is a node without
/// branches; a closed curve without nodes is one loop branch.
Graph build_graph(const cv::Mat& skeleton);

/// Removes spurs: branches from a junction to an end point with fewer than `min_length` pixels,
/// shortest first, at most (branches at the junction - 2) per junction and pass, until none is
/// left. Modifies `skeleton` in place and returns the graph of the result.
Graph prune_spurs(cv::Mat& skeleton, double min_length);

}  // namespace inklearn::skeleton
