// The controller's default stack (DESIGN.md's table, from the paper's Experiment 1 and IV).
#pragma once

#include <ahqp/controller/stack.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/tasks/cartesian_limits_constraint.hpp>
#include <ahqp/tasks/joint_limits_constraint.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ahqp::controller {

/// The robot folder's workspace box on x_d (robot.yaml `workspace`: m, in W) and its ẍ_d limits;
/// without one, the CartesianLimits defaults (an unbounded box). Used by the default stack.
tasks::CartesianLimits default_cartesian_limits(const robot::RobotModel& model);

/// A level of the caller's own tasks (e.g. user constraints), placed in the default stack right
/// below the limit levels and above every objective.
struct ExtraLevel {
  std::string name;
  struct Entry {
    std::shared_ptr<tasks::Task> task;
    bool active = true;
  };
  std::vector<Entry> tasks;
};

struct DefaultStackOptions {
  tasks::Layout layout = tasks::Layout::kAugmented;
  int m = 6;
  double fade_time = 0.5;                                 ///< s, the stack's transition time
  tasks::Vector6d K_p = tasks::Vector6d::Constant(10.0);  ///< CLIK gain (1/s)
  tasks::TargetTaskSettings target;
  double posture_gain = 2.0;  ///< 1/s
  double yield_gain = 5.0;    ///< 1/s (free behaviour)
  double rho = 1e-2;          ///< regularisation weight
  tasks::JointLimitsSettings joint_limits;
  /// Empty: default_cartesian_limits(model).
  std::optional<tasks::CartesianLimits> cartesian_limits;
  bool torque_limits = true;
  double torque_scale = 1.0;  ///< fraction of τ_max the torque level allows through (19)
  /// Levels placed between "torque" (or "hard") and "clik", in this order.
  std::vector<ExtraLevel> extra_levels;
};

/// Task ids in the stack made by make_default_stack (-1: not in this layout).
struct DefaultStackIds {
  int joint_limits = -1, cartesian_limits = -1, torque_limits = -1;
  int clik = -1, target = -1, yield = -1, posture = -1, regularisation = -1;
  std::vector<int> extra;  ///< the extra levels' tasks, in their order
};

/// Levels "hard" (joint limits with the jerk-limited braking bound, x_d box/velocity/acceleration),
/// "torque" ((19); only with `torque_limits`: below the kinematic limits so that they are never
/// traded against it, docs/notation.md), the `extra_levels`, "clik" (10), "target" (12; the yield
/// task waits there, inactive, for the free behaviour), "posture" (13, q_ref = the model's home),
/// "regularisation" (11, ρ χ = 0). The target starts at the tool pose of the model's home
/// configuration. Allocates (setup).
Stack make_default_stack(const robot::RobotModel& model, const DefaultStackOptions& options = {},
                         DefaultStackIds* ids = nullptr);

}  // namespace ahqp::controller
