// FaultyRobot between the MuJoCo plant and the controller: a NaN or Inf in any measured entry
// latches the safe state on the very tick it arrives, with a finite torque, and not before.
#include <ahqp/faults/faulty_robot.hpp>
#include <ahqp/faults/soak_stack.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/sim/mujoco_plant.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <gtest/gtest.h>

#include <string>

namespace ahqp::faults {
namespace {

const std::string kSource = AHQP_SOURCE_DIR;

TEST(FaultLatch, NonFiniteMeasurementLatchesOnItsTick) {
  const robot::RobotModel model = robot::RobotModel::load(kSource + "/models/panda/panda.xml");
  sim::PlantSettings settings;
  settings.scene_file = kSource + "/models/scenes/panda_table.xml";
  settings.arm_joints = model.joint_names();
  sim::MujocoPlant plant(settings);
  const int n = model.num_joints();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  robot::RobotData data(model);
  robot::update(model, data, model.home(), zero);
  const Eigen::Isometry3d X_W0 = robot::frame_pose(model, data, model.tool_frame());
  controller::Controller controller(model, make_soak_stack(model, model.home(), X_W0));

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
          if (k > 150) EXPECT_EQ(status, controller::TickStatus::kSafeStateHeld) << where;
          ASSERT_TRUE(controller.data().tau.allFinite()) << where;
          robot.write_torque(state.t, controller.data().tau);
        }
      }
    }
  }
}

}  // namespace
}  // namespace ahqp::faults
