// The supervisor's defaults on the physics plant (MuJoCo Panda on its table, default gains): a push
// at the tool of at most 30 N lasting at most 0.15 s never switches; a steady pull of 20 N held for
// 1 s always switches, within 0.5 s of its start. Six directions each.
#include "panda_fixture.hpp"

#include <ahqp/sim/mujoco_plant.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace ahqp::controller {
namespace {

struct PushRun {
  int switches_to_free = 0;
  double first_switch_t = -1.0;
  double max_e_q = 0.0;
};

// Holds the home pose for 0.5 s, applies `force` at the tool from t = 0.5 s for `duration`, runs
// until t = 3 s, and reports the switches.
PushRun run_with_force(const Eigen::Vector3d& force, double duration) {
  sim::PlantSettings plant_settings;
  plant_settings.scene_file = std::string(AHQP_SOURCE_DIR) + "/models/scenes/panda_table.xml";
  sim::MujocoPlant plant(plant_settings);
  const robot::RobotModel& model = testing::panda();
  plant.reset(model.home(), Eigen::VectorXd::Zero(7));
  const int tool = plant.add_point_load("tcp");
  Controller controller(model, make_default_stack(model));
  robot::RobotState state;
  state.resize(7);
  plant.read_state(state);
  controller.reset(state.q, state.dq);
  PushRun run;
  const double start = 0.5;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 1e-3;
    plant.set_point_force(tool,
                          t >= start && t < start + duration ? force : Eigen::Vector3d::Zero());
    plant.read_state(state);
    const TickStatus status = controller.tick(state.q, state.dq);
    EXPECT_FALSE(is_fault(status)) << to_string(status);
    plant.write_torque(t, controller.data().tau);
    run.max_e_q = std::max(run.max_e_q, controller.data().e_q);
  }
  const ComplianceSupervisor& supervisor = controller.supervisor();
  for (int i = 0; i < std::min(supervisor.num_events(), supervisor.max_events()); ++i) {
    if (supervisor.event(i).to != Behaviour::kFree) continue;
    if (run.switches_to_free++ == 0) run.first_switch_t = supervisor.event(i).t - start;
  }
  return run;
}

const Eigen::Vector3d kDirections[] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                       Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY(),
                                       Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};

TEST(SupervisorOnPlant, ShortPushesNeverSwitch) {
  for (const Eigen::Vector3d& direction : kDirections) {
    const PushRun run = run_with_force(30.0 * direction, 0.15);
    EXPECT_EQ(run.switches_to_free, 0)
        << "push along " << direction.transpose() << ", max e_q " << run.max_e_q;
  }
}

TEST(SupervisorOnPlant, SteadyPullsSwitchWithinHalfASecond) {
  for (const Eigen::Vector3d& direction : kDirections) {
    const PushRun run = run_with_force(20.0 * direction, 1.0);
    EXPECT_GE(run.switches_to_free, 1)
        << "pull along " << direction.transpose() << ", max e_q " << run.max_e_q;
    EXPECT_GE(run.first_switch_t, 0.0);
    EXPECT_LE(run.first_switch_t, 0.5) << "pull along " << direction.transpose();
  }
}

}  // namespace
}  // namespace ahqp::controller

namespace ahqp::controller {
namespace {

// A grasp: the plant and the controller learn the same 1 kg payload in the same tick. g(q) takes it
// at once (the rate limiter spreads the torque step over a few ticks), so e_q stays far below the
// switching threshold and nothing switches.
TEST(SupervisorOnPlant, PayloadChangeAtAGraspDoesNotSwitch) {
  sim::PlantSettings plant_settings;
  plant_settings.scene_file = std::string(AHQP_SOURCE_DIR) + "/models/scenes/panda_table.xml";
  sim::MujocoPlant plant(plant_settings);
  const robot::RobotModel& model = testing::panda();
  plant.reset(model.home(), Eigen::VectorXd::Zero(7));
  Controller controller(model, make_default_stack(model));
  robot::RobotState state;
  state.resize(7);
  plant.read_state(state);
  controller.reset(state.q, state.dq);
  robot::Payload payload;
  payload.mass = 1.0;
  payload.com = Eigen::Vector3d(0.0, 0.0, 0.1);
  payload.inertia = Eigen::Matrix3d::Identity() * 1e-3;
  double max_e_q_after = 0.0;
  Eigen::VectorXd g_before;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 1e-3;
    if (k == 500) {
      g_before = controller.data().context.g;
      ASSERT_EQ(plant.set_payload(payload), sim::PlantError::kNone);
      ASSERT_EQ(controller.set_payload(payload), robot::PayloadError::none);
    }
    plant.read_state(state);
    ASSERT_FALSE(is_fault(controller.tick(state.q, state.dq)));
    plant.write_torque(t, controller.data().tau);
    if (k == 501) {
      // The payload entered g(q): 1 kg more at the flange loads the shoulder and elbow.
      EXPECT_GT((controller.data().context.g - g_before).cwiseAbs().maxCoeff(), 1.0);
    }
    if (k >= 500) max_e_q_after = std::max(max_e_q_after, controller.data().e_q);
  }
  EXPECT_EQ(controller.supervisor().num_events(), 0);
  EXPECT_LT(max_e_q_after, 0.5 * controller.supervisor().settings().threshold);
}

}  // namespace
}  // namespace ahqp::controller

namespace ahqp::controller {
namespace {

struct ReachRun {
  int switches_to_free = 0;
  double max_deviation = 0.0;  // the supervisor's judged deviation, in the constrained behaviour
  double max_e_q = 0.0;        // the raw ‖q − q_d‖∞
};

// Nobody touches the arm: the target jumps between three far-apart poses of the box (0.3–0.5 m
// apart), 2.5 s each, so the reference runs at the target's speed cap and the wrist joints at about
// 1 rad/s. The default box, stack, gains and supervisor.
ReachRun run_fast_reaches(bool expect_lag) {
  sim::PlantSettings plant_settings;
  plant_settings.scene_file = std::string(AHQP_SOURCE_DIR) + "/models/scenes/panda_table.xml";
  sim::MujocoPlant plant(plant_settings);
  const robot::RobotModel& model = testing::panda();
  plant.reset(model.home(), Eigen::VectorXd::Zero(7));
  ControllerSettings settings;
  settings.supervisor.expect_lag = expect_lag;
  // The lag model alone is judged here: the friction weighting (which also relaxes joint 7, the
  // one that lags) is off.
  settings.supervisor.friction_torque = 0.0;
  DefaultStackIds ids;
  Controller controller(model, make_default_stack(model, {}, &ids), settings);
  auto& target = static_cast<tasks::TargetTask&>(controller.stack().task(ids.target));
  robot::RobotState state;
  state.resize(7);
  plant.read_state(state);
  controller.reset(state.q, state.dq);
  const Eigen::Vector3d targets[] = {{0.6, 0.3, 0.3}, {0.4, -0.3, 0.6}, {0.35, 0.1, 0.2}};
  ReachRun run;
  for (int k = 0; k < 7500; ++k) {
    if (k % 2500 == 0) target.set_target(testing::home_orientation_at(targets[k / 2500]));
    plant.read_state(state);
    const TickStatus status = controller.tick(state.q, state.dq);
    EXPECT_FALSE(is_fault(status)) << to_string(status) << " at tick " << k;
    if (is_fault(status)) break;
    plant.write_torque(k * 1e-3, controller.data().tau);
    run.max_e_q = std::max(run.max_e_q, controller.data().e_q);
    if (controller.data().behaviour == Behaviour::kConstrained) {
      run.max_deviation = std::max(run.max_deviation, controller.supervisor().deviation());
    }
  }
  run.switches_to_free = controller.supervisor().num_events();
  return run;
}

// The plant lags a fast reference by more than the threshold (joint 7: stiffness 50 N·m/rad
// against its armature and damping) for longer than the dwell; judged against the lag the
// reference motion explains, a reach is not taken for a push.
TEST(SupervisorOnPlant, FastReachesWithNobodyTouchingDoNotSwitch) {
  const double threshold = SupervisorSettings{}.threshold;
  const ReachRun raw = run_fast_reaches(false);
  // The case is a real one: without the lag model the raw deviation crosses the threshold.
  EXPECT_GT(raw.max_deviation, threshold);
  EXPECT_GE(raw.switches_to_free, 1);
  const ReachRun judged = run_fast_reaches(true);
  EXPECT_EQ(judged.switches_to_free, 0) << "max deviation " << judged.max_deviation;
  EXPECT_LT(judged.max_deviation, threshold);
  EXPECT_GT(judged.max_e_q, threshold);  // the raw error is still there
}

}  // namespace
}  // namespace ahqp::controller
