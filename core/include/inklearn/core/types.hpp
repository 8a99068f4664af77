#pragma once
/// \file types.hpp
/// Value types that cross plugin boundaries besides the Mixture: trajectories with a covariance
/// per step, images, strokes, and the per-component time line used by curved-axis regression.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace inklearn {

/// A sampled trajectory: T time stamps, T x D positions, optionally one D x D covariance per
/// step (empty when the producer has none).
struct Trajectory {
  Eigen::VectorXd time;
  Eigen::MatrixXd position;
  std::vector<Eigen::MatrixXd> covariance;

  Eigen::Index steps() const { return position.rows(); }
  Eigen::Index dim() const { return position.cols(); }
};

/// An 8-bit grayscale image, row-major, 0 = ink, 255 = paper. No OpenCV in core.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;

  std::uint8_t at(int col, int row) const {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)];
  }
};

/// One stroke of a character: its ink samples (N x 2, columns u = col, v = row) and its prior
/// trajectory (M x 2 polyline from the stroke's start to its end: writing direction).
struct Stroke {
  Eigen::MatrixXd samples;
  Eigen::MatrixXd median;
};

/// The strokes of one image, in writing order. `details` holds what the extractor wants a reader
/// of the run to see (e.g. a registration's confidence); the pipeline writes it into summary.json.
struct StrokeSet {
  int width = 0;
  int height = 0;
  std::vector<Stroke> strokes;
  nlohmann::json details = nlohmann::json::object();
};

/// Time interval and time marginal of each component of a stroke's spatial mixture, produced by
/// time encoding (method.md §3) and consumed by curved-axis regression (§4.2). Component k covers
/// t in [start[k], start[k] + span[k]]; its arc position at time t is
/// l1 = direction[k] * (t - start[k]) + l1_min[k] ... (see method.md §4.2).
struct ComponentTimeline {
  std::vector<int> order;         ///< component indices in writing order
  std::vector<double> start;      ///< per component (indexed by component): time at its start
  std::vector<double> span;       ///< per component: duration (arc-length span)
  std::vector<double> l1_origin;  ///< per component: L1 value at its start
  std::vector<double> direction;  ///< per component: +1 or -1, sign of dL1/dt
  std::vector<double> time_mean;  ///< per component: mean of t over its samples
  std::vector<double> time_var;   ///< per component: variance of t over its samples
};

}  // namespace inklearn
