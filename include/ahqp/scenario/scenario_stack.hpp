// The controller a scenario runs: the controller's default stack (controller::make_default_stack)
// with the scenario's gains, or a controller configuration file (io::load_controller_config).
#pragma once

#include <ahqp/controller/controller.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/scenario/scenario.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>

namespace ahqp::scenario {

/// The stack and settings of a scenario's controller, before the Controller is built.
struct ScenarioController {
  std::unique_ptr<controller::Stack> stack;
  controller::ControllerSettings settings;
};

/// From `scenario.controller_config` when given, else DESIGN.md's default stack with the
/// `controller:` section's values. Either way the posture reference is `q_ref` (the start
/// configuration) and every target task starts at `X_Wt`. Δt = `dt`. Throws std::runtime_error
/// naming the file for a configuration that cannot be used. Setup (allocates).
ScenarioController make_scenario_controller(const Scenario& scenario,
                                            const robot::RobotModel& model,
                                            const Eigen::VectorXd& q_ref,
                                            const Eigen::Isometry3d& X_Wt, double dt);

}  // namespace ahqp::scenario
