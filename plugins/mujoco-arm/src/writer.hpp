#pragma once
// Writing a character with the arm: targets from the learnt trajectories, the joint plan with
// lift-off and approach between strokes and per-stroke time scaling, the simulation and the ink
// left by the brush's contacts (docs/robot.md).
#include <memory>

#include "arm.hpp"
#include "inklearn/core/kinds/executor.hpp"

namespace inklearn::mujoco_arm {

struct WriterOptions {
  double hover = 0.01;              ///< m above the paper while travelling between strokes
  double lift_time = 0.15;          ///< s for lifting off and for descending
  double settle_time = 0.1;         ///< s resting pressed at a stroke's start (the spring settles)
  double travel_speed = 0.2;        ///< m/s: mean speed of the travel between strokes
  double min_compression = 0.5e-3;  ///< m: the lightest press while writing (keeps contact)
  double velocity_margin = 0.8;     ///< a plan may use this share of each joint's velocity limit
  double acceleration_limit = 40;   ///< rad/s^2 per joint inside a stroke
  double bandwidth_hz = 15;         ///< joint controller bandwidth
  int calibration_points = 8;
};

/// The canvas <-> world map of a paper placement (kinds/executor.hpp).
class PaperFrame {
 public:
  PaperFrame(const PaperPlacement& paper, int width, int height);
  Eigen::Vector2d world(const Eigen::Vector2d& uv) const;
  Eigen::Vector2d canvas(const Eigen::Vector2d& xy) const;
  double metres_per_px() const { return s_; }

 private:
  Eigen::Vector2d centre_, a_, b_, mid_;
  double s_;
};

/// Executes the request with the arm model. \throws DataError for an unreachable placement or
/// target, AlgorithmError when the simulation fails.
ExecutionResult write(const std::shared_ptr<const Model>& model, const BrushGeometry& brush,
                      const WriterOptions& options, const ExecutionRequest& request);

}  // namespace inklearn::mujoco_arm
