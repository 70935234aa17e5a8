// The libfranka torque callback driven without a robot, for the tests and the benchmark: the lift
// scenario's controller (built as the backend builds it) and a MuJoCo plant standing in for the
// Panda, which gets the command plus g(q) of our model (the robot adds gravity itself).
#pragma once
#include "torque_callback.hpp"

#include <ahqp/robot/robot_model.hpp>
#include <ahqp/scenario/scenario_file.hpp>
#include <ahqp/scenario/scenario_stack.hpp>
#include <ahqp/sim/mujoco_plant.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <optional>
#include <string>

namespace ahqp::franka::testing_support {

// The lift scenario's controller and a plant at its start, as the backend builds them.
struct Rig {
  // cutoff_frequency: the callback's low-pass (1000: off, so that a command is exactly τ − g(q)
  // until the rate limit acts).
  explicit Rig(double duration = -1.0, double cutoff_frequency = 1000.0)
      : scenario(scenario::load_scenario(std::string(AHQP_SOURCE_DIR) + "/scenarios/lift.yaml")),
        model(robot::RobotModel::load(scenario.robot_model, scenario.robot_limits)),
        gravity_data(model) {
    if (duration > 0.0) scenario.duration = duration;
    sim::PlantSettings p = scenario.plant;
    p.arm_joints = model.joint_names();
    plant.emplace(p);
    plant->reset(model.home(), Eigen::VectorXd::Zero(7));
    robot::RobotData probe(model);
    robot::update(model, probe, model.home(), Eigen::VectorXd::Zero(7));
    Eigen::Isometry3d X_Wt = robot::frame_pose(model, probe, model.tool_frame());
    X_Wt.translation() = scenario.initial_target->position;
    scenario::ScenarioController made =
        scenario::make_scenario_controller(scenario, model, model.home(), X_Wt, 1e-3);
    controller.emplace(model, std::move(*made.stack), made.settings);
    for (int id = 0; id < controller->stack().num_tasks(); ++id) {
      if (auto* t = dynamic_cast<tasks::TargetTask*>(&controller->stack().task(id))) target = t;
    }
    options.cutoff_frequency = cutoff_frequency;
    callback.emplace(scenario, model, *controller, target, options, result);
    state.tau_J_d = {};
  }
  // The robot's state from the plant; tau_J_d is the last command (as the robot reports it).
  void measure() {
    for (std::size_t i = 0; i < 7; ++i) {
      state.q[i] = plant->true_q()(static_cast<Eigen::Index>(i));
      state.dq[i] = plant->true_dq()(static_cast<Eigen::Index>(i));
    }
  }
  // The robot applies the command plus its gravity model (our model, no load) for 1 ms.
  void apply(const ::franka::Torques& command) {
    Eigen::VectorXd q = plant->true_q();
    robot::update(model, gravity_data, q, Eigen::VectorXd::Zero(7));
    Eigen::VectorXd tau(7);
    for (int i = 0; i < 7; ++i) {
      tau(i) = command.tau_J[static_cast<std::size_t>(i)] + robot::gravity(gravity_data)(i);
    }
    plant->write_torque(plant->time(), tau);
    state.tau_J_d = command.tau_J;
  }
  scenario::Scenario scenario;
  robot::RobotModel model;
  robot::RobotData gravity_data;
  std::optional<sim::MujocoPlant> plant;
  std::optional<controller::Controller> controller;
  tasks::TargetTask* target = nullptr;
  scenario::RunResult result;
  FrankaRunOptions options;
  std::optional<TorqueCallback> callback;
  ::franka::RobotState state{};
};

}  // namespace ahqp::franka::testing_support
