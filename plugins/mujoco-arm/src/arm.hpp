#pragma once
// The writing arm over the MuJoCo adapter: inverse kinematics with joint limits, the brush's
// pressed-width model and its press-test calibration, and the joint-space plan of a writing
// (strokes, lift-off and approach between them, time scaling). docs/robot.md has the model.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mujoco_adapter.hpp"

namespace inklearn::mujoco_arm {

/// The tool's orientation while writing: its axis (the site's z) points straight down.
Eigen::Matrix3d writing_rotation();

/// The minimum-jerk blend of s in [0, 1] (clamped): 0 to 1 with zero velocity and acceleration at
/// both ends.
double min_jerk(double s);

struct IkOptions {
  double tolerance = 1e-5;  ///< m: position error accepted (orientation: tolerance / 0.01 m)
  double damping = 1e-3;    ///< lambda of damped least squares (m or rad)
  int max_iterations = 200;
};

struct IkResult {
  JointVector q = JointVector::Zero();
  double position_error = 0.0;  ///< m
  double rotation_error = 0.0;  ///< rad
  int iterations = 0;
  bool reached = false;
};

/// Damped least squares on the 6 x 6 site Jacobian, joints clamped to their limits each iteration.
class InverseKinematics {
 public:
  InverseKinematics(std::shared_ptr<const Model> model, IkOptions options = {});
  /// Solves for the site "brush_base" at `position` with `rotation`, starting from `seed`.
  IkResult solve(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation, const JointVector& seed);
  /// A seed for targets in front of the arm (elbow up, tool down), refined onto `position`.
  IkResult solve_from_home(const Eigen::Vector3d& position);
  Kinematics& kinematics() { return kin_; }

 private:
  std::shared_ptr<const Model> model_;
  IkOptions options_;
  Kinematics kin_;
};

/// The brush as a cone of bristles: pressed by c (m) its footprint on the paper is a disc of
/// radius r(c) = tip_radius + c tan(spread).
struct BrushGeometry {
  double tip_radius = 0.25e-3;  ///< m: the footprint of the untouched tip
  double spread = 0.7;          ///< rad: half-angle of the bristle cone (40 deg)
  double radius(double compression) const;
  double compression_for(double radius) const;
};

/// The press test: the arm presses the brush onto the paper to commanded depths and measures the
/// steady compression and force; width = 2 r(compression). Rows are in increasing depth.
struct PressCalibration {
  Eigen::VectorXd depth, compression, force, width;  ///< m, m, N, m
  /// The commanded depth that gives `compression` (linear interpolation; clamped to the table).
  double depth_for(double compression) const;
};

/// Runs the press test at `where` (on the paper, m) for `points` depths up to 90 % of the
/// brush's travel. \throws AlgorithmError when the compression does not grow with the depth.
PressCalibration press_test(const std::shared_ptr<const Model>& model, const BrushGeometry& brush,
                            const Eigen::Vector2d& where, int points = 10);

/// A joint-space reference sampled at the simulation time step.
struct JointPlan {
  std::vector<JointVector> q, qd, qdd;
  std::vector<Eigen::Vector3d> site;  ///< commanded "brush_base" position
  std::vector<int> stroke;            ///< stroke index, -1 for lift-off / travel / approach / settling
};

/// Central differences of q at step dt (velocity and acceleration), one-sided at the ends.
void differentiate(JointPlan& plan, double dt);

}  // namespace inklearn::mujoco_arm
