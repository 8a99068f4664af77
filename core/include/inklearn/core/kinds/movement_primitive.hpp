#pragma once
/// \file kinds/movement_primitive.hpp
/// Slot "movement-primitive": learns a trajectory and reproduces / generalises it
/// (new start, goal, duration).
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "inklearn/core/plugin.hpp"
#include "inklearn/core/progress.hpp"
#include "inklearn/core/types.hpp"

namespace inklearn {

/// A rollout request. Empty start/goal = the demonstration's; time_scale multiplies the duration
/// (2 = twice as slow); dt <= 0 = the demonstration's mean step.
struct RolloutSpec {
  Eigen::VectorXd start;
  Eigen::VectorXd goal;
  double time_scale = 1.0;
  double dt = 0.0;
};

class INKLEARN_CORE_EXPORT MovementPrimitive : public Plugin {
 public:
  ~MovementPrimitive() override;
  PluginKind kind() const final { return PluginKind::kMovementPrimitive; }
  /// Learns from a demonstration (>= 3 steps, strictly increasing time, finite).
  void learn(const Trajectory& demo, const RunContext& ctx);
  /// Integrates the learnt system. \throws AlgorithmError if called before learn().
  Trajectory rollout(const RolloutSpec& spec) const;
  /// The learnt parameters (weights, gains, start, goal, duration) as JSON.
  nlohmann::json parameters() const;

 protected:
  virtual void do_learn(const Trajectory& demo, const RunContext& ctx) = 0;
  virtual Trajectory do_rollout(const RolloutSpec& spec) const = 0;
  virtual nlohmann::json do_parameters() const = 0;
  bool learnt_ = false;
};

}  // namespace inklearn
