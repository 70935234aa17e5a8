// YAML configuration: the shipped example loads and runs; each kind of mistake is an error that
// names the file, the line and what was expected.
#include "config_error_support.hpp"
#include "panda_fixture.hpp"

#include <ahqp/controller/cartesian_stiffness.hpp>
#include <ahqp/io/controller_config.hpp>
#include <ahqp/tasks/joint_limits_constraint.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <gtest/gtest.h>

#include <string>

namespace ahqp::io {
namespace {

using controller::testing::panda;
using testing::error_of;

TEST(ControllerConfig, ShippedExampleBuildsTheDefaultStackAndRuns) {
  ControllerConfig config =
      load_controller_config(std::string(AHQP_SOURCE_DIR) + "/examples/panda_stack.yaml", panda());
  ASSERT_TRUE(config.stack);
  EXPECT_EQ(config.stack->num_levels(), 6);
  EXPECT_EQ(config.stack->level_name(1), "torque");
  EXPECT_EQ(config.stack->level_name(3), "target");
  const int yield = config.stack->find_task("yield");
  ASSERT_GE(yield, 0);
  EXPECT_FALSE(config.stack->placement(yield).active);
  EXPECT_EQ(config.settings.K_qp(6), 50.0);
  controller::Controller controller(panda(), std::move(*config.stack), config.settings);
  controller::testing::KinematicLoop loop(controller);
  for (int k = 0; k < 3000; ++k) ASSERT_FALSE(controller::is_fault(loop.step()));
  // The configured target (0.7, 0, 0.4) is reached.
  EXPECT_LT((controller.data().X_Wd.translation() - Eigen::Vector3d(0.7, 0.0, 0.4)).norm(), 1e-3);
}

TEST(ControllerConfig, CartesianStiffnessGivesTheFittedJointGains) {
  // A position stiffness (3 numbers), fitted along two poses with a damping ratio: the loaded
  // K_qp and K_qd are controller::fit_joint_gains' with the configuration's bounds and the
  // folder's stiffness for the joints the position leaves free.
  const ControllerConfig config = parse_controller_config(
      "gains:\n  cartesian_stiffness: [800, 800, 800]\n  damping_ratio: 0.8\n"
      "  fit_poses: [[0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398],\n"
      "              [0.1, -0.685398, 0.1, -2.256194, 0.1, 1.670796, 0.885398]]\n",
      "s.yaml", panda());
  controller::JointStiffnessFitSettings settings;
  settings.K_default = panda().description().stiffness;
  settings.damping_ratio = 0.8;
  Eigen::VectorXd k(3);
  k << 800, 800, 800;
  Eigen::VectorXd p1(7), p2(7);
  p1 << 0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398;
  p2 << 0.1, -0.685398, 0.1, -2.256194, 0.1, 1.670796, 0.885398;
  const controller::JointStiffnessFit fit =
      controller::fit_joint_gains(panda(), {p1, p2}, k.asDiagonal().toDenseMatrix(), settings);
  ASSERT_TRUE(fit.ok) << fit.message;
  EXPECT_LT((config.settings.K_qp - fit.K_qp).norm(), 1e-9 * fit.K_qp.norm());
  EXPECT_LT((config.settings.K_qd - fit.K_qd).norm(), 1e-9 * fit.K_qd.norm());
  EXPECT_TRUE((config.settings.K_qp.array() > 0.0).all());
  EXPECT_TRUE((config.settings.K_qp.array() <= io::bounds::kJointStiffnessMax).all());
  EXPECT_NE(
      error_of("gains: {K_qp: [1, 1, 1, 1, 1, 1, 1], cartesian_stiffness: [1, 1, 1, 1, 1, 1]}\n")
          .find("not both"),
      std::string::npos);
  // The 2000 N/m, 150 N·m/rad at home: no diagonal K_qp <= 3000 realises it; the error
  // names the field, the residual and the joints on the bound (main returned 1e5 on joints 1, 4).
  const std::string refused =
      error_of("gains:\n  cartesian_stiffness: [2000, 2000, 2000, 150, 150, 150]\n");
  EXPECT_NE(refused.find("gains.cartesian_stiffness"), std::string::npos) << refused;
  EXPECT_NE(refused.find("relative residual"), std::string::npos) << refused;
  EXPECT_NE(refused.find("upper bound K_max: 1, 4"), std::string::npos) << refused;
  EXPECT_NE(error_of("gains:\n  cartesian_stiffness: [800, 800]\n").find("3 (N/m"),
            std::string::npos);
  EXPECT_NE(error_of("gains:\n  damping_ratio: 1\n").find("go with cartesian_stiffness"),
            std::string::npos);
}

TEST(ControllerConfig, NoTasksGivesTheDefaultStack) {
  const ControllerConfig config = parse_controller_config("layout: classical\n", "s.yaml", panda());
  EXPECT_FALSE(config.stack->layout().augmented());
  EXPECT_GE(config.stack->find_task("clik"), 0);
}

TEST(ControllerConfig, JointLimitKeysReachTheConstraint) {
  const ControllerConfig config = parse_controller_config(
      "tasks:\n  - {name: j, type: joint_limits, braking_jerk_fraction: 0.3, scale: 0.9, "
      "tracking_error_max: 0.05}\n  - {name: box, type: cartesian_limits}\n"
      "  - {name: tq, type: torque_limits}\nlevels:\n  - {name: hard, tasks: [j, box]}\n"
      "  - {name: torque, tasks: [tq]}\n",
      "s.yaml", panda());
  const auto& limits = dynamic_cast<const tasks::JointLimitsConstraint&>(
      config.stack->task(config.stack->find_task("j")));
  EXPECT_EQ(limits.settings().braking_jerk_fraction, 0.3);
  EXPECT_EQ(limits.settings().scale, 0.9);
  EXPECT_EQ(limits.settings().tracking_error_max, 0.05);
  const std::string bad = error_of(
      "tasks:\n  - {name: j, type: joint_limits, tracking_error_max: -1}\nlevels:\n"
      "  - {name: hard, tasks: [j]}\n");
  EXPECT_NE(bad.find("tasks[0].tracking_error_max: expected a number >= 0"), std::string::npos)
      << bad;
}

TEST(ControllerConfig, SupervisorOffsetAndTargetLeadKeysAreRead) {
  const ControllerConfig config = parse_controller_config(
      "supervisor: {offset_time: 0.8, rest_rate: 0.003, offset_limit: 0.005, expect_lag: false}\n"
      "tasks:\n  - {name: j, type: joint_limits}\n  - {name: box, type: cartesian_limits}\n"
      "  - {name: tq, type: torque_limits}\n  - {name: t, type: target, max_lead: 0.002}\n"
      "levels:\n  - {name: hard, tasks: [j, box]}\n  - {name: torque, tasks: [tq]}\n"
      "  - {name: a, tasks: [t]}\n",
      "s.yaml", panda());
  EXPECT_EQ(config.settings.supervisor.offset_time, 0.8);
  EXPECT_EQ(config.settings.supervisor.rest_rate, 0.003);
  EXPECT_EQ(config.settings.supervisor.offset_limit, 0.005);
  EXPECT_FALSE(config.settings.supervisor.expect_lag);
  EXPECT_TRUE(controller::SupervisorSettings{}.expect_lag);
  const auto& target =
      dynamic_cast<const tasks::TargetTask&>(config.stack->task(config.stack->find_task("t")));
  EXPECT_EQ(target.settings().max_lead, 0.002);
  const std::string bad = error_of("supervisor: {offset_limit: -0.1}\n");
  EXPECT_NE(bad.find("supervisor.offset_limit: expected a number >= 0"), std::string::npos) << bad;
  const std::string not_bool = error_of("supervisor: {expect_lag: 3}\n");
  EXPECT_NE(not_bool.find("supervisor.expect_lag"), std::string::npos) << not_bool;
}

TEST(ControllerConfig, MistakesNameTheFileLineAndExpectation) {
  const std::string unknown = error_of("layout: augmented\nfade_tim: 0.3\n");
  EXPECT_NE(unknown.find("stack.yaml:2:1: fade_tim: unknown key"), std::string::npos) << unknown;

  const std::string type = error_of("dt: fast\n");
  EXPECT_NE(type.find("stack.yaml:1:5: dt: expected a finite number"), std::string::npos) << type;

  const std::string negative = error_of("gains:\n  K_qp: [600, 600, -1, 600, 250, 150, 50]\n");
  EXPECT_NE(negative.find("stack.yaml:2:"), std::string::npos) << negative;
  EXPECT_NE(negative.find("gains.K_qp[2]: expected a number in [0, 3000], got -1"),
            std::string::npos)
      << negative;

  const std::string missing = error_of(
      "tasks:\n  - {name: clik, type: clik}\nlevels:\n  - {name: a, tasks: [clik, target]}\n");
  EXPECT_NE(missing.find("stack.yaml:4:"), std::string::npos) << missing;
  EXPECT_NE(missing.find("levels[0].tasks[1]: names a missing task 'target'"), std::string::npos)
      << missing;

  const std::string gain = error_of(
      "tasks:\n  - {name: p, type: posture, gain: -2}\nlevels:\n  - {name: a, tasks: [p]}\n");
  EXPECT_NE(gain.find("stack.yaml:2:"), std::string::npos) << gain;
  EXPECT_NE(gain.find("tasks[0].gain: expected a number in [0, 1000], got -2"), std::string::npos)
      << gain;

  const std::string task_key = error_of(
      "tasks:\n  - {name: p, type: posture, gian: 2}\nlevels:\n  - {name: a, tasks: [p]}\n");
  EXPECT_NE(task_key.find("tasks[0].gian: unknown key"), std::string::npos) << task_key;

  const std::string bad_yaml = error_of("gains: [1, 2\n");
  EXPECT_NE(bad_yaml.find("stack.yaml:"), std::string::npos) << bad_yaml;
  EXPECT_NE(bad_yaml.find("not valid YAML"), std::string::npos) << bad_yaml;

  const std::string supervisor = error_of("supervisor: {threshold: 0.001, release: 0.002}\n");
  EXPECT_NE(supervisor.find("supervisor: expected 0 <= release < threshold"), std::string::npos)
      << supervisor;
}

}  // namespace
}  // namespace ahqp::io
