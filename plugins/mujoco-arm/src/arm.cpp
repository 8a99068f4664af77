#include "arm.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "inklearn/core/errors.hpp"

namespace inklearn::mujoco_arm {
namespace {

// Orientation error of `current` towards `target` (axis-angle vector, small-angle form).
Eigen::Vector3d rotation_error(const Eigen::Matrix3d& current, const Eigen::Matrix3d& target) {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) e += current.col(i).cross(target.col(i));
  return 0.5 * e;
}

}  // namespace

double min_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

Eigen::Matrix3d writing_rotation() {
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // tool x = world x, tool z = down
  return r;
}

InverseKinematics::InverseKinematics(std::shared_ptr<const Model> model, IkOptions options)
    : model_(model), options_(options), kin_(std::move(model)) {}

IkResult InverseKinematics::solve(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                                  const JointVector& seed) {
  const auto& limits = model_->arm().joint_limits;
  IkResult r;
  r.q = seed.cwiseMax(limits.col(0)).cwiseMin(limits.col(1));
  Eigen::Vector3d x;
  Eigen::Matrix3d rot;
  Jacobian jac;
  const double rot_tolerance = options_.tolerance / 0.01;
  const double lambda2 = options_.damping * options_.damping;
  for (r.iterations = 0; r.iterations <= options_.max_iterations; ++r.iterations) {
    kin_.evaluate(r.q, x, rot, &jac);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = position - x;
    e.tail<3>() = rotation_error(rot, rotation);
    r.position_error = e.head<3>().norm();
    r.rotation_error = e.tail<3>().norm();
    if (r.position_error <= options_.tolerance && r.rotation_error <= rot_tolerance) {
      r.reached = true;
      return r;
    }
    if (r.iterations == options_.max_iterations) break;
    // Steps longer than 5 cm are shortened: the linearisation holds only nearby.
    const double scale = std::min(1.0, 0.05 / std::max(1e-12, r.position_error));
    const Eigen::Matrix<double, 6, 6> a = jac * jac.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
    const JointVector dq = jac.transpose() * a.ldlt().solve(scale * e);
    r.q = (r.q + dq).cwiseMax(limits.col(0)).cwiseMin(limits.col(1));
  }
  return r;
}

IkResult InverseKinematics::solve_from_home(const Eigen::Vector3d& position) {
  // Shoulder up and forward, elbow bent, wrist turning the tool down (see docs/robot.md).
  const double yaw = std::atan2(position.y(), position.x());
  JointVector home;
  home << yaw, 0.9, 1.5, 0.75, -1.5708, 0.0;
  // Approach from above in stages: a single long jump may end in another posture.
  IkResult r;
  r.q = home;
  for (double lift : {0.30, 0.15, 0.05, 0.0}) {
    r = solve(position + Eigen::Vector3d(0, 0, lift), writing_rotation(), r.q);
    if (!r.reached && lift == 0.0) return r;
  }
  return r;
}

double BrushGeometry::radius(double compression) const {
  return tip_radius + std::max(0.0, compression) * std::tan(spread);
}

double BrushGeometry::compression_for(double r) const { return std::max(0.0, (r - tip_radius) / std::tan(spread)); }

double PressCalibration::depth_for(double c) const {
  const Eigen::Index n = compression.size();
  if (c <= compression[0]) return depth[0];
  if (c >= compression[n - 1]) return depth[n - 1];
  Eigen::Index i = 1;
  while (compression[i] < c) ++i;
  const double w = (c - compression[i - 1]) / (compression[i] - compression[i - 1]);
  return depth[i - 1] + w * (depth[i] - depth[i - 1]);
}

PressCalibration press_test(const std::shared_ptr<const Model>& model, const BrushGeometry& brush,
                            const Eigen::Vector2d& where, int points) {
  const ArmDescription& arm = model->arm();
  InverseKinematics ik(model);
  const Eigen::Vector3d above(where.x(), where.y(), 0.01);
  const IkResult start = ik.solve_from_home(above);
  if (!start.reached) throw DataError("press test: the arm cannot reach the paper at its centre");
  const double dt = arm.timestep;
  const int descend = static_cast<int>(std::lround(0.25 / dt)), hold = static_cast<int>(std::lround(0.35 / dt)),
            average = static_cast<int>(std::lround(0.1 / dt));
  PressCalibration cal;
  cal.depth.resize(points);
  cal.compression.resize(points);
  cal.force.resize(points);
  cal.width.resize(points);
  for (int p = 0; p < points; ++p) {
    const double depth = 0.9 * arm.brush_travel * (p + 1) / points;
    JointPlan plan;
    JointVector q = start.q;
    for (int k = 0; k < descend + hold; ++k) {
      const double z = 0.01 + (-depth - 0.01) * min_jerk(static_cast<double>(k) / descend);
      const IkResult r = ik.solve(Eigen::Vector3d(where.x(), where.y(), z), writing_rotation(), q);
      if (!r.reached)
        throw DataError("press test: the arm cannot press the brush " + std::to_string(depth * 1e3) + " mm");
      q = r.q;
      plan.q.push_back(q);
    }
    differentiate(plan, dt);
    Simulation sim(model, start.q);
    double c = 0.0, f = 0.0;
    for (std::size_t k = 0; k < plan.q.size(); ++k) {
      sim.step(plan.q[k], plan.qd[k], plan.qdd[k]);
      if (k + average >= plan.q.size()) {
        c += sim.state().compression / average;
        f += sim.state().normal_force / average;
      }
    }
    cal.depth[p] = depth;
    cal.compression[p] = c;
    cal.force[p] = f;
    cal.width[p] = 2.0 * brush.radius(c);
    if (p > 0 && !(c > cal.compression[p - 1]))
      throw AlgorithmError("press test: the brush compression does not grow with the press depth (" +
                           std::to_string(cal.compression[p - 1] * 1e3) + " mm, then " + std::to_string(c * 1e3) +
                           " mm)");
  }
  return cal;
}

void differentiate(JointPlan& plan, double dt) {
  const std::size_t n = plan.q.size();
  plan.qd.assign(n, JointVector::Zero());
  plan.qdd.assign(n, JointVector::Zero());
  if (n < 2) return;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? k : k + 1;
    plan.qd[k] = (plan.q[b] - plan.q[a]) / (static_cast<double>(b - a) * dt);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? k : k + 1;
    plan.qdd[k] = (plan.qd[b] - plan.qd[a]) / (static_cast<double>(b - a) * dt);
  }
}

}  // namespace inklearn::mujoco_arm
