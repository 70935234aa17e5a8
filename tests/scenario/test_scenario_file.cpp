// Loading scenario files: a good file gives back what it says; each kind of error names the file
// and the line of the offending entry; the shipped scenarios parse.
#include <ahqp/scenario/scenario_file.hpp>

#include <ahqp/io/controller_config.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/sim/force_impulse.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using ahqp::scenario::load_scenario;
using ahqp::scenario::ScenarioError;

const fs::path kSource = AHQP_SOURCE_DIR;

// Writes `text` into a scenario file in the repository's scenarios/ folder layout (a temporary
// folder with links to the models), so that relative paths resolve like in a shipped file.
fs::path write_scenario(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "ahqp_scenario_file_test" / "scenarios";
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".yaml");
  std::ofstream(file) << text;
  return file;
}

std::string header() {
  const std::string models = (kSource / "models").string();
  return "name: t\nduration: 2.0\nrobot:\n  model: " + models +
         "/panda/panda.xml\nplant:\n  scene: " + models + "/scenes/panda_table.xml\n";
}

// The error message of loading `text`, which must fail.
std::string error_of(const std::string& name, const std::string& text) {
  const fs::path file = write_scenario(name, text);
  try {
    load_scenario(file);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << name << ": loaded although it is invalid";
  return {};
}

TEST(ScenarioFile, GoodFileGivesBackItsValues) {
  const fs::path file = write_scenario("good", header() + R"(kind: lift
seed: 42
controller:
  clik_gain: 12.5
  box: {min: [0.1, -0.4, 0.0], max: [0.9, 0.4, 1.0]}
  supervisor: {threshold: 0.01, release: 0.004, dwell_on: 0.25, offset_time: 0.7, rest_rate: 0.003,
               offset_limit: 0.02}
  target: {max_lead: 0.004, lead_time: 0.03}
target: {position: [0.5, 0.1, 0.3], orientation: [0, 1, 0, 0]}
human:
  grasp_time: 1.0
  release_time: 1.5
  stiffness: 400
  waypoints:
    - {t: 1.0, p: [0, 0, 0]}
    - {t: 1.4, p: [0, 0, 0.05]}
disturbances:
  - {t: 0.5, duration: 0.1, direction: [0, 0, 2], magnitude: 10, profile: rectangle}
outputs:
  snapshots: [{name: a, t: 0.3}]
)");
  const ahqp::scenario::Scenario s = load_scenario(file);
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.kind, ahqp::scenario::ScenarioKind::kLift);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_DOUBLE_EQ(s.duration, 2.0);
  EXPECT_DOUBLE_EQ(s.controller.clik_gain, 12.5);
  EXPECT_DOUBLE_EQ(s.controller.cartesian.p_min.y(), -0.4);
  EXPECT_DOUBLE_EQ(s.controller.cartesian.p_max.z(), 1.0);
  EXPECT_DOUBLE_EQ(s.controller.supervisor.threshold, 0.01);
  EXPECT_DOUBLE_EQ(s.controller.supervisor.dwell_on, 0.25);
  EXPECT_DOUBLE_EQ(s.controller.supervisor.offset_time, 0.7);
  EXPECT_DOUBLE_EQ(s.controller.supervisor.rest_rate, 0.003);
  EXPECT_DOUBLE_EQ(s.controller.supervisor.offset_limit, 0.02);
  EXPECT_DOUBLE_EQ(s.controller.target.max_lead, 0.004);
  EXPECT_DOUBLE_EQ(s.controller.target.lead_time, 0.03);
  ASSERT_TRUE(s.initial_target.has_value());
  EXPECT_DOUBLE_EQ(s.initial_target->position.y(), 0.1);
  ASSERT_TRUE(s.initial_target->orientation.has_value());
  EXPECT_DOUBLE_EQ(s.initial_target->orientation->x(), 1.0);
  ASSERT_TRUE(s.human.has_value());
  EXPECT_DOUBLE_EQ(s.human->stiffness, 400.0);
  ASSERT_EQ(s.human->waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(s.human->waypoints[1].p.z(), 0.05);
  ASSERT_EQ(s.disturbances.size(), 1u);
  EXPECT_EQ(s.disturbances[0].profile, ahqp::sim::ImpulseProfile::kRectangle);
  ASSERT_EQ(s.snapshots.size(), 1u);
  EXPECT_EQ(s.snapshots[0].name, "a");
  EXPECT_TRUE(fs::exists(s.plant.scene_file));
}

TEST(ScenarioFile, TheSupervisorSectionIsTheControllerConfigurationsReader) {
  // Issue 13.3: controller.supervisor takes the controller configuration's keys (expect_lag was
  // refused here before) with its checks and wording, and the configuration the scenario's
  // (identify_*).
  const ahqp::scenario::Scenario s = load_scenario(write_scenario(
      "supervisor",
      header() + "controller:\n  supervisor: {expect_lag: false, identify_time: 0.3}\n"));
  EXPECT_FALSE(s.controller.supervisor.expect_lag);
  EXPECT_DOUBLE_EQ(s.controller.supervisor.identify_time, 0.3);
  const ahqp::io::ControllerConfig config = ahqp::io::parse_controller_config(
      "supervisor: {identify_time: 0.3, identify_limit: 0.2}\n", "c.yaml",
      ahqp::robot::RobotModel::load(kSource / "models/panda"));
  EXPECT_DOUBLE_EQ(config.settings.supervisor.identify_limit, 0.2);
  const std::string message = error_of(
      "release", header() + "controller:\n  supervisor: {threshold: 0.01, release: 0.02}\n");
  EXPECT_NE(message.find("release.yaml:8:15: controller.supervisor: expected 0 <= release < "
                         "threshold"),
            std::string::npos)
      << message;
}

TEST(ScenarioFile, UnknownKeyNamesFileLineAndKey) {
  // header() has 6 lines; the unknown key is on line 9.
  const std::string message =
      error_of("unknown", header() + "controller:\n  clik_gain: 3\n  stifness: 4\n");
  EXPECT_NE(message.find("unknown.yaml:9:"), std::string::npos) << message;
  EXPECT_NE(message.find("stifness"), std::string::npos) << message;
}

TEST(ScenarioFile, WrongTypeNamesFileLineAndField) {
  const std::string message = error_of("type", header() + "seed: 1\nduration_x: 1\n");
  EXPECT_NE(message.find("type.yaml:8:"), std::string::npos) << message;
  const std::string number = error_of("number", header() + "controller:\n  clik_gain: fast\n");
  EXPECT_NE(number.find("number.yaml:8:"), std::string::npos) << number;
  EXPECT_NE(number.find("controller.clik_gain"), std::string::npos) << number;
  EXPECT_NE(number.find("expected a finite number"), std::string::npos) << number;
}

TEST(ScenarioFile, OutOfRangeAndWrongLengthAreErrors) {
  const std::string negative = error_of(
      "negative", header() + "human:\n  grasp_time: -1\n  waypoints: [{t: 0, p: [0, 0, 0]}]\n");
  EXPECT_NE(negative.find("negative.yaml:8:"), std::string::npos) << negative;
  EXPECT_NE(negative.find("human.grasp_time"), std::string::npos) << negative;
  const std::string length = error_of("length", header() + "target: {position: [0.5, 0.1]}\n");
  EXPECT_NE(length.find("length.yaml:7:"), std::string::npos) << length;
  EXPECT_NE(length.find("expected a list of 3 numbers, got 2 entries"), std::string::npos)
      << length;
}

TEST(ScenarioFile, APushAboveTheCapIsRefused) {
  // sim::kMaxPushMagnitude (500 N): a larger push is a collision, not an interaction.
  const auto push = [](double magnitude) {
    return header() +
           "disturbances:\n  - {t: 1, duration: 0.1, direction: [0, -1, 0], magnitude: " +
           std::to_string(magnitude) + "}\n";
  };
  const std::string message = error_of("push_cap", push(501.0));
  EXPECT_NE(message.find("push_cap.yaml:8:"), std::string::npos) << message;
  EXPECT_NE(message.find("disturbances[0].magnitude: expected a number in [0, 500], got 501"),
            std::string::npos)
      << message;
  const ahqp::scenario::Scenario at_cap = load_scenario(write_scenario("push_at_cap", push(500.0)));
  ASSERT_EQ(at_cap.disturbances.size(), 1u);
  EXPECT_EQ(at_cap.disturbances[0].magnitude, 500.0);
  // The schedule refuses it too (the soak and the API build pushes without the reader).
  ahqp::sim::ForceImpulse big;
  big.magnitude = 600.0;
  EXPECT_NE(big.validate().find("at most 500 N"), std::string::npos) << big.validate();
  big.magnitude = ahqp::sim::kMaxPushMagnitude;
  EXPECT_EQ(big.validate(), "");
}

TEST(ScenarioFile, MissingRequiredAndMissingFilesAreErrors) {
  const std::string missing = error_of("missing", "name: t\nrobot: {model: x}\n");
  EXPECT_NE(missing.find("missing.yaml"), std::string::npos) << missing;
  EXPECT_NE(missing.find("duration"), std::string::npos) << missing;
  const std::string no_model =
      error_of("nomodel", "name: t\nduration: 1\nrobot:\n  model: nowhere/panda.xml\n");
  EXPECT_NE(no_model.find("nomodel.yaml:4:"), std::string::npos) << no_model;
  EXPECT_NE(no_model.find("no such file"), std::string::npos) << no_model;
  EXPECT_NE(std::string(error_of("kind", header() + "kind: lifting\n")).find("kind.yaml:7:"),
            std::string::npos);
}

TEST(ScenarioFile, BadYamlNamesLine) {
  const std::string message = error_of("syntax", header() + "target: {position: [0.5, 0.1\n");
  EXPECT_NE(message.find("syntax.yaml:"), std::string::npos) << message;
  EXPECT_NE(message.find("not valid YAML"), std::string::npos) << message;
}

TEST(ScenarioFile, ShippedScenariosParse) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const ahqp::scenario::Scenario s = load_scenario(entry.path());
    EXPECT_EQ(s.name, entry.path().stem().string());
    EXPECT_NE(s.kind, ahqp::scenario::ScenarioKind::kGeneric);
    ++count;
  }
  EXPECT_GE(count, 2);
}

}  // namespace
