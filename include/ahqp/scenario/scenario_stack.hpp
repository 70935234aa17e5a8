// The controller a scenario runs: DESIGN.md's default stack with the scenario's gains.
#pragma once

#include <ahqp/controller/controller.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/scenario/scenario.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ahqp::scenario {

/// Levels, highest first: "hard" (joint limits with braking distance, the Cartesian box, ẋ_d and
/// ẍ_d limits, torque limits (19)), "clik" (10), "target" (12) with the yield task (inactive until
/// the free behaviour), "posture" (13) towards `q_ref`, "regularisation" (11). Tasks are named
/// after their level except "joint_limits", "cartesian_limits", "torque_limits" and "yield".
controller::Stack make_scenario_stack(const ControllerSection& section,
                                      const robot::RobotModel& model, const Eigen::VectorXd& q_ref,
                                      const Eigen::Isometry3d& X_Wt);

/// The controller settings of the section (gains, supervisor; Δt = `dt`).
controller::ControllerSettings make_controller_settings(const ControllerSection& section,
                                                        double dt);

}  // namespace ahqp::scenario
