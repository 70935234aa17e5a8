// Off-nominal scenario runs (issue 11): the shipped scenarios edited the way a new user would —
// a hard push, a hard hand, a stack with m = 3 and the full joint limits, a start outside the joint
// ranges or outside the box. Every commanded limit holds (the limit checker at 1e-9), the arm is
// never lost (no safe state, speeds back within their limits 0.3 s after the disturbance, at rest,
// no saturated torque run beyond 50 ticks outside a disturbance) and the figures are in the
// metrics.
#include <ahqp/scenario/scenario_file.hpp>
#include <ahqp/scenario/scenario_metrics.hpp>
#include <ahqp/scenario/scenario_runner.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using namespace ahqp;

const fs::path kSource = AHQP_SOURCE_DIR;

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void replace(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

// A shipped scenario with edits, written beside the shipped ones (its relative paths resolve);
// outputs off.
struct Edited {
  Edited(const std::string& shipped, const std::string& name) {
    text = read_text(kSource / "scenarios" / shipped);
    const std::size_t outputs = text.find("\noutputs:");
    if (outputs != std::string::npos) text.resize(outputs + 1);
    // One folder per edit, its models/ a fresh link to this source tree's (a link left by another
    // checkout would load that checkout's robot folders).
    file =
        fs::temp_directory_path() / "ahqp_scenario_safety" / name / "scenarios" / (name + ".yaml");
    fs::create_directories(file.parent_path());
    const fs::path models = file.parent_path().parent_path() / "models";
    fs::remove(models);
    fs::create_directory_symlink(kSource / "models", models);
  }
  nlohmann::ordered_json run() const {
    {
      std::ofstream out(file);
      out << text;
    }
    const scenario::Scenario s = scenario::load_scenario(file);
    result = scenario::run_scenario(s);
    return scenario::scenario_metrics(s, result);
  }
  std::string text;
  fs::path file;
  mutable scenario::RunResult result;
};

int safe_state_ticks(const scenario::RunResult& run) {
  int ticks = 0;
  for (const auto& s : run.log.samples) {
    ticks += s.status.find("safe state") != std::string::npos ||
                     s.status.find("non-finite") != std::string::npos ||
                     s.status.find("out of range") != std::string::npos
                 ? 1
                 : 0;
  }
  return ticks;
}

void expect_recovered(const nlohmann::ordered_json& m, const scenario::RunResult& run,
                      const std::string& what) {
  EXPECT_TRUE(m["completed"].get<bool>()) << what;
  EXPECT_EQ(m["limit_violations"].get<int>(), 0) << what << ": " << m["first_limit_violations"];
  EXPECT_EQ(safe_state_ticks(run), 0) << what;
  EXPECT_GE(m["disturbances"].get<int>(), 1) << what;
  EXPECT_LE(m["max_measured_speed_ratio"].get<double>(), 1.0) << what;
  EXPECT_LE(m["max_saturated_run_ticks"].get<int>(), 50) << what;
  EXPECT_EQ(m["disturbances_not_at_rest"].get<int>(), 0) << what;
  // At rest at the end.
  EXPECT_LT(run.log.samples.back().dq.cwiseAbs().maxCoeff(), 0.05) << what;
}

TEST(ScenarioSafety, HardSidewaysPushIsBrakedToRest) {
  for (const std::string push :
       {"{t: 1.0, duration: 0.15, direction: [0, -1, 0], magnitude: 200.0}",
        "{t: 1.0, duration: 0.12, direction: [0.5, 0.5, -0.7], magnitude: 280.0, profile: "
        "rectangle}"}) {
    Edited e("disturbance.yaml", "hard_push");
    const std::size_t from = e.text.find("\ndisturbances:");
    ASSERT_NE(from, std::string::npos);
    e.text.resize(from + 1);
    e.text += "disturbances:\n  - " + push + "\n";
    replace(e.text, "duration: 10.5", "duration: 4.0");
    const nlohmann::ordered_json m = e.run();
    expect_recovered(m, e.result, push);
  }
}

TEST(ScenarioSafety, HardPushWithAWrongGravityModelComesToRest) {
  // Link masses x0.5 and x1.5 against the controller's model: the braking mode's damping alone
  // let the arm sink at Δg / K_brake (joint 4 at 0.17 rad/s for the 3 s after a 250 N push), so
  // it never came to rest and the mode never ended. The catch holds it where it slowed.
  for (const std::string scale : {"0.5", "1.5"}) {
    Edited e("disturbance.yaml", "hard_push_masses");
    const std::size_t from = e.text.find("\ndisturbances:");
    ASSERT_NE(from, std::string::npos);
    e.text.resize(from + 1);
    e.text +=
        "disturbances:\n  - {t: 1.0, duration: 0.15, direction: [0, -1, 0], magnitude: 250}\n";
    replace(e.text, "duration: 10.5", "duration: 4.0");
    replace(e.text, "  scene: ../models/scenes/panda_table.xml",
            "  scene: ../models/scenes/panda_table.xml\n  link_mass_scale: [" + scale + ", " +
                scale + ", " + scale + ", " + scale + ", " + scale + ", " + scale + ", " + scale +
                "]");
    const nlohmann::ordered_json m = e.run();
    expect_recovered(m, e.result, "masses x" + scale);
    EXPECT_LT(m["braking_ticks"].get<int>(), 2000) << scale;  // braked, then back in control
  }
}

TEST(ScenarioSafety, HardHandInTheLiftIsBrakedToRest) {
  Edited e("lift.yaml", "hard_hand");
  replace(e.text, "force_limit: 60.0", "force_limit: 200.0");
  replace(e.text, "stiffness: 500.0", "stiffness: 5000.0");
  const nlohmann::ordered_json m = e.run();
  EXPECT_TRUE(m["completed"].get<bool>());
  EXPECT_EQ(m["limit_violations"].get<int>(), 0) << m["first_limit_violations"];
  EXPECT_EQ(safe_state_ticks(e.result), 0);
  EXPECT_LE(m["max_measured_speed_ratio"].get<double>(), 1.0);
  EXPECT_LE(m["max_saturated_run_ticks"].get<int>(), 50);
  EXPECT_EQ(m["disturbances_not_at_rest"].get<int>(), 0);
}

TEST(ScenarioSafety, EveryStackHoldsEveryLimit) {
  // m = 3 with the full joint limits (main gave q̈_d = 20.0004 > 20 on joint 7 at tick 4), and the
  // full limits with m = 6 (jerk 6e-9 beyond its limit at a switch).
  for (const std::string edit :
       {"  joint_limits_scale: 1.0\n  m: 3", "  m: 3", "  joint_limits_scale: 1.0",
        "  joint_limits_scale: 0.3\n  m: 3"}) {
    Edited e("lift.yaml", "every_stack");
    replace(e.text, "  joint_limits_scale: 0.5", edit);
    const nlohmann::ordered_json m = e.run();
    EXPECT_TRUE(m["completed"].get<bool>()) << edit;
    EXPECT_EQ(m["limit_violations"].get<int>(), 0) << edit << ": " << m["first_limit_violations"];
  }
}

TEST(ScenarioSafety, StartOutsideTheJointRangeIsBroughtInside) {
  Edited e("disturbance.yaml", "outside_range");
  // The ready pose with joint 1 0.05 rad beyond its upper limit (2.8973) and joint 7 beyond its
  // lower one (−2.8973).
  replace(e.text, "  model: ../models/panda/panda.xml",
          "  model: ../models/panda/panda.xml\n  initial_q: [2.9473, -0.785, 0.0, -2.356, 0.0, "
          "1.571, -2.9373]");
  replace(e.text, "duration: 10.5", "duration: 3.0");
  const nlohmann::ordered_json m = e.run();
  EXPECT_TRUE(m["completed"].get<bool>());
  EXPECT_EQ(m["limit_violations"].get<int>(), 0) << m["first_limit_violations"];
  EXPECT_EQ(safe_state_ticks(e.result), 0);
  const auto& last = e.result.log.samples.back();
  // The references are held inside the range (limit_violations above); the measured q may sit
  // outside by the impedance's static error: 1.1 mrad on joint 7 with the gravity estimate (issue
  // 12.4, merged 2026-12-22), so 2 mrad here (was 1 mrad).
  EXPECT_LE(last.q(0), 2.8973 + 2e-3);
  EXPECT_GE(last.q(6), -2.8973 - 2e-3);
}

TEST(ScenarioSafety, StartFarOutsideTheJointRangeIsRefused) {
  // Joint 4 0.57 rad above its upper limit (−0.0698): run, the plant's joint stop threw it back
  // at 4.8 q̇_max. Beyond the controller's position margin (0.1 rad) the start is refused, naming
  // the entry; at 0.1 rad it still runs (the test above covers 0.05 rad).
  for (const std::string q4 : {"0.5", "-3.2"}) {
    Edited e("disturbance.yaml", "far_outside_range");
    replace(e.text, "  model: ../models/panda/panda.xml",
            "  model: ../models/panda/panda.xml\n  initial_q: [0.0, -0.785, 0.0, " + q4 +
                ", 0.0, 1.571, 0.785]");
    try {
      e.run();
      ADD_FAILURE() << "initial_q[3] = " << q4 << " was run";
    } catch (const std::runtime_error& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find("far_outside_range.yaml: robot.initial_q[3]: " + q4 + " rad is"),
                std::string::npos)
          << what;
      EXPECT_NE(what.find("joint4's range"), std::string::npos) << what;
    }
  }
  Edited inside("disturbance.yaml", "at_the_margin");
  replace(inside.text, "  model: ../models/panda/panda.xml",
          "  model: ../models/panda/panda.xml\n  initial_q: [0.0, -0.785, 0.0, 0.03, 0.0, 1.571, "
          "0.785]");
  replace(inside.text, "duration: 10.5", "duration: 0.5");
  EXPECT_NO_THROW(inside.run());
}

TEST(ScenarioSafety, StartOutsideTheBoxIsBroughtInsideWithoutAJump) {
  Edited e("disturbance.yaml", "outside_box");
  // The ready tool is at x ≈ 0.31 m: a box from x = 0.45 m excludes it by 0.14 m.
  replace(e.text, "box: {min: [0.2, -0.5, 0.05]", "box: {min: [0.45, -0.5, 0.05]");
  replace(e.text, "duration: 10.5", "duration: 4.0");
  const nlohmann::ordered_json m = e.run();
  EXPECT_TRUE(m["completed"].get<bool>());
  EXPECT_EQ(m["limit_violations"].get<int>(), 0) << m["first_limit_violations"];
  const auto& samples = e.result.log.samples;
  EXPECT_GE(samples.front().x_d(0), 0.45 - 1e-9);  // x_d starts inside
  double largest_step = 0.0;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    largest_step =
        std::max(largest_step, (samples[k].x_d.head<3>() - samples[k - 1].x_d.head<3>()).norm());
  }
  EXPECT_LE(largest_step, 1.7e-3);                // the tool's 1.7 m/s over one tick
  EXPECT_GE(samples.back().x_a(0), 0.45 - 2e-3);  // the tool came inside
}

}  // namespace
