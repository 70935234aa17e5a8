// FaultyRobot between the MuJoCo plant and the controller: a NaN or Inf in any measured entry
// latches the safe state on the very tick it arrives, with a finite torque, and not before.
#include <ahqp/faults/faulty_robot.hpp>
#include <ahqp/faults/soak_stack.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/sim/mujoco_plant.hpp>
#include <ahqp/tasks/cartesian_half_space_constraint.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace ahqp::faults {
namespace {

const std::string kSource = AHQP_SOURCE_DIR;

// The shipped Panda, its MuJoCo plant on the table and the soak's controller, at home.
struct Rig {
  static sim::PlantSettings plant_settings(const robot::RobotModel& model) {
    sim::PlantSettings settings;
    settings.scene_file = kSource + "/models/scenes/panda_table.xml";
    settings.arm_joints = model.joint_names();
    return settings;
  }
  static Eigen::Isometry3d home_tool(const robot::RobotModel& model) {
    robot::RobotData data(model);
    robot::update(model, data, model.home(), Eigen::VectorXd::Zero(model.num_joints()));
    return robot::frame_pose(model, data, model.tool_frame());
  }
  robot::RobotModel model = robot::RobotModel::load(kSource + "/models/panda/panda.xml");
  sim::MujocoPlant plant{plant_settings(model)};
  Eigen::Isometry3d X_W0 = home_tool(model);
  controller::Controller controller{model, make_soak_stack(model, model.home(), X_W0)};
};

TEST(FaultLatch, NonFiniteMeasurementLatchesOnItsTick) {
  Rig rig;
  const robot::RobotModel& model = rig.model;
  sim::MujocoPlant& plant = rig.plant;
  controller::Controller& controller = rig.controller;
  const Eigen::Isometry3d X_W0 = rig.X_W0;
  const int n = model.num_joints();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);

  for (const FaultKind kind : {FaultKind::kNaN, FaultKind::kInf}) {
    for (const MeasuredChannel channel : {MeasuredChannel::kPosition, MeasuredChannel::kVelocity}) {
      for (int joint = 0; joint < n; ++joint) {
        FaultSchedule schedule(1, n);
        FaultEvent event;
        event.kind = kind;
        event.start_tick = 150;
        event.channel = channel;
        event.joint = joint;
        event.value = joint % 2 == 0 ? 1.0 : -1.0;
        ASSERT_EQ(schedule.add(event), FaultScheduleError::kNone);
        FaultyRobot robot(plant, schedule);
        plant.reset(model.home(), zero);
        robot::RobotState state;
        state.resize(n);
        robot.read_state(state);
        controller.reset(state.q, state.dq);
        Eigen::Isometry3d X_Wt = X_W0;
        X_Wt.translation().x() += 0.1;  // moving when the fault comes
        auto& target = static_cast<tasks::TargetTask&>(
            controller.stack().task(controller.stack().find_task(kTargetTaskName)));
        target.reset_target(X_W0);
        target.set_target(X_Wt);
        for (long k = 0; k < 200; ++k) {
          if (k > 0) robot.read_state(state);
          const controller::TickStatus status = controller.tick(state.q, state.dq);
          const std::string where = std::string(to_string(kind)) + " in " +
                                    std::string(to_string(channel)) + "[" + std::to_string(joint) +
                                    "], tick " + std::to_string(k);
          ASSERT_EQ(controller.data().safe_state, k >= 150) << where;
          if (k == 150) {
            EXPECT_EQ(status, controller::TickStatus::kNonFiniteMeasurement) << where;
          }
          if (k > 150) {
            EXPECT_EQ(status, controller::TickStatus::kSafeStateHeld) << where;
          }
          ASSERT_TRUE(controller.data().tau.allFinite()) << where;
          robot.write_torque(state.t, controller.data().tau);
        }
      }
    }
  }
}

TEST(FaultLatch, StaleMeasurementWhileMovingIsBridgedByExtrapolation) {
  // 20 repeated measurements while the arm moves fast toward a target 0.35 m away: the state the
  // controller uses (x_a, J, the impedance law) follows the plant's true state (read from the
  // plant directly) to a few mrad, where the repeated measurement falls behind by centiradians.
  Rig rig;
  const robot::RobotModel& model = rig.model;
  sim::MujocoPlant& plant = rig.plant;
  controller::Controller& controller = rig.controller;
  const Eigen::Isometry3d X_W0 = rig.X_W0;
  const int n = model.num_joints();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  FaultSchedule schedule(1, n);
  FaultEvent event;
  event.kind = FaultKind::kStale;
  event.start_tick = 400;
  event.duration_ticks = kMaxStaleTicks;
  ASSERT_EQ(schedule.add(event), FaultScheduleError::kNone);
  FaultyRobot robot(plant, schedule);
  plant.reset(model.home(), zero);
  robot::RobotState state, truth;
  state.resize(n);
  truth.resize(n);
  robot.read_state(state);
  controller.reset(state.q, state.dq);
  Eigen::Isometry3d X_Wt = X_W0;
  X_Wt.translation() += Eigen::Vector3d(0.2, 0.25, -0.15);
  auto& target = static_cast<tasks::TargetTask&>(
      controller.stack().task(controller.stack().find_task(kTargetTaskName)));
  target.reset_target(X_W0);
  target.set_target(X_Wt);
  double used_error = 0.0, read_error = 0.0, speed = 0.0;
  for (long k = 0; k < 700; ++k) {
    if (k > 0) robot.read_state(state);
    plant.read_state(truth);
    ASSERT_FALSE(controller::is_fault(controller.tick(state.q, state.dq))) << "tick " << k;
    if (k >= 400 && k < 400 + kMaxStaleTicks) {
      used_error =
          std::max(used_error, (controller.data().context.q - truth.q).cwiseAbs().maxCoeff());
      read_error = std::max(read_error, (state.q - truth.q).cwiseAbs().maxCoeff());
      speed = std::max(speed, truth.dq.cwiseAbs().maxCoeff());
    }
    robot.write_torque(state.t, controller.data().tau);
  }
  EXPECT_EQ(controller.data().bridged_ticks, kMaxStaleTicks);  // each repeat of tick 399's state
  std::printf("stale window: speed %.3f rad/s, repeat behind by %.4f rad, used state by %.5f rad\n",
              speed, read_error, used_error);
  EXPECT_GT(speed, 0.5);        // moving (not vacuous)
  EXPECT_GT(read_error, 0.01);  // the repeat falls behind
  EXPECT_LT(used_error, 0.003);
}

TEST(FaultLatch, ContradictoryPlanesHoldTheReferenceBetweenThemWithoutALimitCycle) {
  // The soak's contradictory_constraints fault during a reach along x: two planes of the "user"
  // level, x <= x_d - 5 cm and x >= x_d + 5 cm, no x_d can meet. Their least-violating point is
  // the middle, where x_d must come to rest (kinematic: the arm follows q_d exactly, so only the
  // references are judged). A one-tick return onto each plane (-d/dt) is a dead-beat demand the
  // hard level's rate limits cannot follow: x_d swung through the middle at up to 0.9 m/s for
  // as long as the planes stood (soak seed 1, episode 274).
  Rig rig;
  controller::Controller& controller = rig.controller;
  controller::Stack& stack = controller.stack();
  const int n = rig.model.num_joints();
  controller.reset(rig.model.home(), Eigen::VectorXd::Zero(n));
  auto& target = static_cast<tasks::TargetTask&>(stack.task(stack.find_task(kTargetTaskName)));
  auto& planes = static_cast<tasks::CartesianHalfSpaceConstraint&>(
      stack.task(stack.find_task(kUserPlanesName)));
  Eigen::Isometry3d X_Wt = rig.X_W0;
  X_Wt.translation().x() += 0.25;
  target.reset_target(rig.X_W0);
  target.set_target(X_Wt);
  Eigen::VectorXd q = rig.model.home(), dq = Eigen::VectorXd::Zero(n);
  double middle = 0.0, speed_at_fault = 0.0, late_speed = 0.0, late_offset = 0.0;
  for (long k = 0; k < 2500; ++k) {
    if (k == 250) {
      middle = controller.data().X_Wd.translation().x();
      speed_at_fault = std::abs(controller.data().xdot_d(0));
      tasks::HalfSpace below;  // x <= x_d - 5 cm
      below.normal = Eigen::Vector3d::UnitX();
      below.offset = middle - 0.05;
      tasks::HalfSpace above;  // x >= x_d + 5 cm
      above.normal = -Eigen::Vector3d::UnitX();
      above.offset = -(middle + 0.05);
      planes.set_plane(0, below);
      planes.set_plane(1, above);
      stack.activate(stack.find_task(kUserPlanesName));
    }
    ASSERT_FALSE(controller::is_fault(controller.tick(q, dq))) << "tick " << k;
    q = controller.data().q_d;
    dq = controller.data().dq_d;
    if (k >= 1500) {
      late_speed = std::max(late_speed, std::abs(controller.data().xdot_d(0)));
      late_offset =
          std::max(late_offset, std::abs(controller.data().X_Wd.translation().x() - middle));
    }
  }
  std::printf(
      "x_d along x: %.3f m/s at the fault; last second: |v| <= %.4f m/s, %.4f m from the "
      "middle\n",
      speed_at_fault, late_speed, late_offset);
  EXPECT_GT(speed_at_fault, 0.05);  // the reference was moving along x when the planes came
  EXPECT_LT(late_speed, 0.01);      // at rest between them, no limit cycle
  EXPECT_LT(late_offset, 0.01);     // on their least-violating point
}

}  // namespace
}  // namespace ahqp::faults
