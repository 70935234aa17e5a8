// YAML configuration: the shipped example loads and runs; each kind of mistake is an error that
// names the file, the line and what was expected.
#include "panda_fixture.hpp"

#include <ahqp/io/controller_config.hpp>

#include <gtest/gtest.h>

#include <string>

namespace ahqp::io {
namespace {

using controller::testing::panda;

std::string error_of(const std::string& yaml) {
  try {
    parse_controller_config(yaml, "stack.yaml", panda());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ControllerConfig, ShippedExampleBuildsTheDefaultStackAndRuns) {
  ControllerConfig config =
      load_controller_config(std::string(AHQP_SOURCE_DIR) + "/examples/panda_stack.yaml", panda());
  ASSERT_TRUE(config.stack);
  EXPECT_EQ(config.stack->num_levels(), 5);
  EXPECT_EQ(config.stack->level_name(2), "target");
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

TEST(ControllerConfig, NoTasksGivesTheDefaultStack) {
  const ControllerConfig config = parse_controller_config("layout: classical\n", "s.yaml", panda());
  EXPECT_FALSE(config.stack->layout().augmented());
  EXPECT_GE(config.stack->find_task("clik"), 0);
}

TEST(ControllerConfig, MistakesNameTheFileLineAndExpectation) {
  const std::string unknown = error_of("layout: augmented\nfade_tim: 0.3\n");
  EXPECT_NE(unknown.find("stack.yaml:2:1: fade_tim: unknown key"), std::string::npos) << unknown;

  const std::string type = error_of("dt: fast\n");
  EXPECT_NE(type.find("stack.yaml:1:5: dt: expected a finite number"), std::string::npos) << type;

  const std::string negative = error_of("gains:\n  K_qp: [600, 600, -1, 600, 250, 150, 50]\n");
  EXPECT_NE(negative.find("stack.yaml:2:"), std::string::npos) << negative;
  EXPECT_NE(negative.find("gains.K_qp[2]: expected a number >= 0"), std::string::npos) << negative;

  const std::string missing = error_of(
      "tasks:\n  - {name: clik, type: clik}\nlevels:\n  - {name: a, tasks: [clik, target]}\n");
  EXPECT_NE(missing.find("stack.yaml:4:"), std::string::npos) << missing;
  EXPECT_NE(missing.find("levels[0].tasks[1]: names a missing task 'target'"), std::string::npos)
      << missing;

  const std::string gain = error_of(
      "tasks:\n  - {name: p, type: posture, gain: -2}\nlevels:\n  - {name: a, tasks: [p]}\n");
  EXPECT_NE(gain.find("stack.yaml:2:"), std::string::npos) << gain;
  EXPECT_NE(gain.find("tasks[0].gain: expected a number >= 0"), std::string::npos) << gain;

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
