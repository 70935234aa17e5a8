// The libfranka backend: connect, configure, then franka::Robot::control() with TorqueCallback
// (the scenario's controller stepped by controller::ControlLoop), and every way it can end.
#include <ahqp/controller/controller.hpp>
#include <ahqp/franka/franka_backend.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/scenario/scenario_stack.hpp>
#include <ahqp/tasks/target_task.hpp>
#include "torque_callback.hpp"

#include <franka/exception.h>
#include <franka/rate_limiting.h>
#include <franka/robot.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

namespace ahqp::franka {

CollisionBehavior interaction_collision_behavior() {
  CollisionBehavior c;
  // Upper: the Panda's joint torque limits (87 N·m joints 1-4, 12 N·m joints 5-7; Franka's
  // datasheet), so the joint reflex is the torque limit itself; lower (contact flags): half.
  c.upper_torque_nominal = {87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0};
  c.upper_torque_acceleration = c.upper_torque_nominal;
  c.upper_force_nominal = {100.0, 100.0, 100.0, 30.0, 30.0, 30.0};
  c.upper_force_acceleration = c.upper_force_nominal;
  for (std::size_t i = 0; i < 7; ++i) {
    c.lower_torque_nominal[i] = 0.5 * c.upper_torque_nominal[i];
    c.lower_torque_acceleration[i] = 0.5 * c.upper_torque_acceleration[i];
  }
  for (std::size_t i = 0; i < 6; ++i) {
    c.lower_force_nominal[i] = 0.5 * c.upper_force_nominal[i];
    c.lower_force_acceleration[i] = 0.5 * c.upper_force_acceleration[i];
  }
  return c;
}

scenario::RunResult run_scenario_on_franka(const scenario::Scenario& scenario,
                                           const FrankaRunOptions& options) {
  const std::string where = scenario.file.string() + ": ";
  for (const scenario::GraspEvent& g : scenario.grasps) {
    if (g.payload) {
      throw std::runtime_error(where +
                               "grasps with payload: true are not supported through "
                               "--robot yet (the object's mass is the plant's; docs/franka.md)");
    }
  }
  if (!(options.cutoff_frequency > 0.0) ||
      options.cutoff_frequency > ::franka::kMaxCutoffFrequency) {
    throw std::runtime_error("cutoff frequency must be in (0, 1000] Hz");
  }
  scenario::RunResult result;
  result.seed = scenario.seed;
  const robot::RobotModel model = [&] {
    try {
      return robot::RobotModel::load(scenario.robot_model, scenario.robot_limits);
    } catch (const std::exception& e) {
      throw std::runtime_error(where + "robot.model: " + e.what());
    }
  }();
  if (model.num_joints() != 7) {
    throw std::runtime_error(where + "robot.model has " + std::to_string(model.num_joints()) +
                             " joints; a Panda has 7");
  }
  result.limits = model.limits();
  constexpr double dt = 1e-3;

  // Connect and configure (before the control loop: the robot refuses settings during a motion).
  std::optional<::franka::Robot> robot;
  ::franka::RobotState initial;
  try {
    robot.emplace(options.host, options.enforce_realtime ? ::franka::RealtimeConfig::kEnforce
                                                         : ::franka::RealtimeConfig::kIgnore);
    if (options.automatic_error_recovery) robot->automaticErrorRecovery();
    const CollisionBehavior& c = options.collision;
    robot->setCollisionBehavior(c.lower_torque_acceleration, c.upper_torque_acceleration,
                                c.lower_torque_nominal, c.upper_torque_nominal,
                                c.lower_force_acceleration, c.upper_force_acceleration,
                                c.lower_force_nominal, c.upper_force_nominal);
    // No payload beyond the robot's configured end effector: our model's gravity below is
    // computed with the same (empty) load, so τ − g(q) + the robot's g(q) = τ.
    robot->setLoad(0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
    initial = robot->readOnce();
  } catch (const ::franka::Exception& e) {
    throw std::runtime_error("robot " + options.host + ": " + e.what());
  }

  Eigen::VectorXd q0(7), zero = Eigen::VectorXd::Zero(7);
  for (int i = 0; i < 7; ++i) q0(i) = initial.q[static_cast<std::size_t>(i)];
  robot::RobotData probe(model);
  robot::update(model, probe, q0, zero);
  const Eigen::Isometry3d X_Wa0 = robot::frame_pose(model, probe, model.tool_frame());
  const auto target_pose = [](const scenario::TargetEvent& e, const Eigen::Isometry3d& current) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = e.orientation ? e.orientation->toRotationMatrix() : current.linear();
    X.translation() = e.position;
    return X;
  };
  const Eigen::Isometry3d X_Wt =
      scenario.initial_target ? target_pose(*scenario.initial_target, X_Wa0) : X_Wa0;
  scenario::ScenarioController made = [&] {
    try {
      return scenario::make_scenario_controller(scenario, model, q0, X_Wt, dt);
    } catch (const std::exception& e) {
      throw std::runtime_error(where + "controller: " + e.what());
    }
  }();
  const Eigen::VectorXd K_qd =
      made.settings.K_qd.size() == 7 ? made.settings.K_qd : Eigen::VectorXd::Constant(7, 10.0);
  controller::Controller controller(model, std::move(*made.stack), made.settings);
  tasks::TargetTask* target_task = nullptr;
  for (int id = 0; id < controller.stack().num_tasks(); ++id) {
    if (auto* t = controller.stack().task(id).as_target()) target_task = t;
  }

  TorqueCallback callback(scenario, model, controller, target_task, options, result);

  const auto start = std::chrono::steady_clock::now();
  try {
    // Our own rate limiter and filter run in the callback; libfranka's are switched off so that
    // the command is limited once.
    robot->control(std::ref(callback), false, ::franka::kMaxCutoffFrequency);
  } catch (const ::franka::ControlException& e) {
    result.failure = std::string("the robot stopped the motion: ") + e.what();
    if (options.automatic_error_recovery) {
      try {
        robot->automaticErrorRecovery();
        result.failure += " (automatic error recovery done)";
      } catch (const ::franka::Exception& r) {
        result.failure += std::string(" (automatic error recovery failed: ") + r.what() + ")";
      }
    }
  } catch (const ::franka::NetworkException& e) {
    result.failure = std::string("connection to the robot lost: ") + e.what();
  } catch (const ::franka::Exception& e) {
    result.failure = std::string("libfranka ended the run: ") + e.what();
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (result.failure.empty()) result.failure = callback.failure();
  result.log.samples.resize(static_cast<std::size_t>(callback.logged()));
  return result;
}

}  // namespace ahqp::franka
