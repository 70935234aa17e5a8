// The compact form of a controller: DESIGN.md's default stack (controller::make_default_stack) with
// its gains and the supervisor, as a scenario's `controller:` section gives it (docs/scenarios.md).
// The controller configuration reader reads it and builds its stack
// (io::controller_from_section, io/controller_config.hpp).
#pragma once

#include <ahqp/controller/compliance_supervisor.hpp>
#include <ahqp/controller/gravity_estimator.hpp>
#include <ahqp/tasks/cartesian_limits_constraint.hpp>
#include <ahqp/tasks/target_task.hpp>
#include <ahqp/tasks/yield_task.hpp>

#include <Eigen/Core>

namespace ahqp::io {

/// The controller's stack (DESIGN.md's default stack, controller::make_default_stack) and gains.
/// Defaults are the default stack's, except the Cartesian box, which is the scenario's.
struct ControllerSection {
  int m = 6;                   ///< Cartesian task dimension (6 pose, 3 position)
  Eigen::VectorXd K_qp, K_qd;  ///< empty: the robot folder's gains (robot.yaml)
  double clik_gain = 10.0;     ///< K_p of (10), 1/s, every row
  /// The target task; max_lead 1 mm unless the file says otherwise (docs/scenarios.md).
  /// The scenarios' target changes go through the critically damped filter (smoothing_stages 2).
  tasks::TargetTaskSettings target{.smoothing_stages = 2, .max_lead = 0.001};
  double posture_gain = 2.0;         ///< gain of (13), 1/s; 0 leaves the posture task out
  double regularisation = 1e-3;      ///< ρ of (11)
  double yield_gain = 5.0;           ///< K_y of the yield task (free behaviour); 0 leaves it out
  tasks::YieldSettings yield;        ///< the free behaviour's admittance (controller.yield)
  double fade_time = 0.5;            ///< s, task transitions
  tasks::CartesianLimits cartesian;  ///< the box on x_d, ẋ_d and ẍ_d limits
  double joint_limits_scale = 1.0;   ///< factor on q̇, q̈, q⃛ limits in the hard level
  double torque_limits_scale = 1.0;  ///< factor on τ_max in (19); 0 leaves (19) out
  controller::SupervisorSettings supervisor;
  controller::GravityEstimatorSettings gravity_estimate;  ///< docs/controller.md
  /// s, ControllerSettings::measurement_filter_time (0: the measured q as read)
  double measurement_filter_time = 0.02;
};

}  // namespace ahqp::io
