#pragma once
// The only interface to MuJoCo (mujoco_adapter.cpp is the only file including <mujoco/mujoco.h>):
// newer MuJoCo versions change the API, so everything else sees Eigen types only. MuJoCo's
// error handler never ends the process here: errors become inklearn errors, and its warning
// counters are checked after every step.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace inklearn::mujoco_arm {

constexpr int kArmJoints = 6;
using JointVector = Eigen::Matrix<double, kArmJoints, 1>;
using Jacobian = Eigen::Matrix<double, 6, kArmJoints>;  // rows: linear (3), angular (3)

/// What the rest of the plugin needs to know of a loaded arm model.
struct ArmDescription {
  std::vector<std::string> joint_names;  ///< j1..j6
  Eigen::Matrix<double, kArmJoints, 2> joint_limits;
  JointVector velocity_limits;  ///< from the custom numeric "velocity_limits"
  JointVector torque_limits;    ///< from the motors' ctrlrange
  double timestep = 0.0;
  double brush_stiffness = 0.0;  ///< N/m of the slide joint "brush"
  double brush_travel = 0.0;     ///< m: largest compression (the slide joint's lower range)
  double tip_radius = 0.0;       ///< m: radius of the geom "brush_tip"
};

/// A loaded, read-only model (shared by kinematics and simulations; one mjData each).
class Model {
 public:
  /// Parses MJCF text (`source` names it in errors). Loading uses MuJoCo's global state, so it is
  /// serialised. \throws DataError for a corrupt model or one without the names the plugin needs.
  static std::shared_ptr<const Model> from_xml(const std::string& xml, const std::string& source);
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
  const ArmDescription& arm() const { return arm_; }

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  explicit Model(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  ArmDescription arm_;
};

/// Forward kinematics of the site "brush_base" (the uncompressed tip) for inverse kinematics.
class Kinematics {
 public:
  explicit Kinematics(std::shared_ptr<const Model> model);
  ~Kinematics();
  /// Position (m) and rotation (columns: the site's axes in the world) of "brush_base" at q, and
  /// its 6 x 6 Jacobian with respect to the arm joints.
  void evaluate(const JointVector& q, Eigen::Vector3d& position, Eigen::Matrix3d& rotation, Jacobian* jacobian);

 private:
  std::shared_ptr<const Model> model_;
  struct Data;
  std::unique_ptr<Data> data_;
};

/// The sensed state after a step.
struct SimState {
  double time = 0.0;
  JointVector q = JointVector::Zero(), qd = JointVector::Zero();
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();  ///< site "tip", m
  Eigen::Vector4d tip_quat = Eigen::Vector4d(1, 0, 0, 0);
  double compression = 0.0;   ///< m, >= 0: how far the bristles are pushed into the holder
  double normal_force = 0.0;  ///< N: the paper's push on the brush (0 without contact)
  bool contact = false;
};

/// One simulation: the arm under a computed-torque joint controller, the brush and the paper.
class Simulation {
 public:
  Simulation(std::shared_ptr<const Model> model, const JointVector& q0);
  ~Simulation();
  /// Sets the joint torques tau = M (qdd* + kp e + kd e') + bias (clipped to the motors' ranges)
  /// and advances one time step. \throws AlgorithmError when MuJoCo reports an error or raises a
  /// warning counter (instability, bad values, full contact buffers).
  void step(const JointVector& q_target, const JointVector& qd_target, const JointVector& qdd_target);
  const SimState& state() const { return state_; }
  /// How many steps had a joint torque clipped to its motor's range.
  long saturated_steps() const { return saturated_; }
  void set_gains(double bandwidth_hz);

 private:
  void sense();
  std::shared_ptr<const Model> model_;
  struct Data;
  std::unique_ptr<Data> data_;
  SimState state_;
  double kp_ = 0.0, kd_ = 0.0;
  long saturated_ = 0;
};

/// The MuJoCo version the plugin runs with, e.g. "2.2.2".
std::string mujoco_version();

}  // namespace inklearn::mujoco_arm
