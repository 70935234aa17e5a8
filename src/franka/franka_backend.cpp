// The libfranka backend: connect, configure, then franka::Robot::control() with TorqueCallback
// (the scenario's controller stepped by controller::ControlLoop), and every way it can end.
#include <ahqp/controller/controller.hpp>
#include <ahqp/franka/franka_backend.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/scenario/scenario_stack.hpp>
#include <ahqp/scenario/scene_setup.hpp>
#include <ahqp/sim/mujoco_plant.hpp>
#include <ahqp/tasks/target_task.hpp>
#include "torque_callback.hpp"

#include <franka/exception.h>
#include <franka/lowpass_filter.h>
#include <franka/rate_limiting.h>
#include <franka/robot.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <stdexcept>

namespace ahqp::franka {
namespace {

static_assert(kDefaultTorqueCutoffHz == ::franka::kDefaultCutoffFrequency,
              "the default cutoff is libfranka's");

// What the robot is told at a payload grasp: the object of the scenario's scene (its mass and
// inertia, and its centre of mass where the scene has it at the start: an object is grasped
// where it lies), relative to the flange of the measured configuration.
class SceneLoads {
 public:
  SceneLoads(const scenario::Scenario& s, const robot::RobotModel& model)
      : model_(model), data_(model), plant_(make_plant(s, model)) {
    Eigen::VectorXd q0 = model.home();
    if (s.initial_q) q0 = *s.initial_q;
    plant_.reset(q0, Eigen::VectorXd::Zero(model.num_joints()));
    scenario::place_seeded_items(plant_, s, s.seed);
  }
  robot::Payload load(const std::string& object, const std::array<double, 7>& q) {
    Eigen::VectorXd qv(7);
    for (int i = 0; i < 7; ++i) qv(i) = q[static_cast<std::size_t>(i)];
    robot::update(model_, data_, qv, Eigen::VectorXd::Zero(7));
    const Eigen::Isometry3d X_WF = robot::frame_pose(model_, data_, model_.flange_frame());
    const int body = plant_.body_id(object);
    robot::Payload p;
    p.mass = plant_.body_mass(body);
    const Eigen::Isometry3d X_WB = plant_.body_pose(body);
    p.com = X_WF.inverse() * X_WB.translation();
    return p;
  }

 private:
  static sim::MujocoPlant make_plant(const scenario::Scenario& s, const robot::RobotModel& m) {
    sim::PlantSettings p = s.plant;
    p.arm_joints = m.joint_names();
    p.perturbation.link_mass_seed = s.seed;  // the plant franka-sim and the runner build
    try {
      return sim::MujocoPlant(p);
    } catch (const std::exception& e) {
      throw std::runtime_error(s.file.string() + ": plant: " + e.what());
    }
  }
  const robot::RobotModel& model_;
  robot::RobotData data_;
  sim::MujocoPlant plant_;
};

}  // namespace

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
  if (!(options.cutoff_frequency > 0.0) ||
      !(options.cutoff_frequency <= ::franka::kMaxCutoffFrequency)) {
    throw std::runtime_error("cutoff frequency " + std::to_string(options.cutoff_frequency) +
                             " Hz: expected a value in (0, 1000] Hz (1000 = no filter)");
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
  result.dt = dt;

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
    // No payload beyond the robot's configured end effector until a grasp announces one: our
    // model's gravity below is computed with the same load, so τ − g(q) + the robot's g(q) = τ.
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

  // The loads of the payload grasps: the object's mass from the scene, its centre of mass where
  // the scene has it, relative to the flange at the grasp (docs/franka.md, Payloads).
  std::optional<SceneLoads> loads;
  for (const scenario::GraspEvent& g : scenario.grasps) {
    if (g.payload && !loads) loads.emplace(scenario, model);
  }
  const auto tell_load = [&](const scenario::GraspEvent& g, const ::franka::RobotState& state) {
    const robot::Payload load = g.attach ? loads->load(g.object, state.q) : robot::Payload{};
    std::array<double, 3> com{};
    std::array<double, 9> inertia{};
    for (int i = 0; i < 3; ++i) com[static_cast<std::size_t>(i)] = load.com(i);
    Eigen::Map<Eigen::Matrix3d>(inertia.data()) = load.inertia;
    robot->setLoad(load.mass, com, inertia);
    callback.load_told(load);
  };

  const auto start = std::chrono::steady_clock::now();
  try {
    for (const scenario::GraspEvent& g : scenario.grasps) {
      if (g.payload && g.t <= 0.5 * dt) tell_load(g, initial);
    }
    // Our own rate limiter and filter run in the callback; libfranka's are switched off so that
    // the command is limited once. A payload grasp ends a motion (setLoad is refused during
    // one): tell the robot, then go on with the same callback.
    for (;;) {
      robot->control(std::ref(callback), false, ::franka::kMaxCutoffFrequency);
      const int grasp = callback.pending_grasp();
      if (grasp < 0) break;
      tell_load(scenario.grasps[static_cast<std::size_t>(grasp)], robot->readOnce());
    }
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
  callback.finish();  // the writer thread's last rows, log.csv closed, the figures of every tick
  return result;
}

}  // namespace ahqp::franka
