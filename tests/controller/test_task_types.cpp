// Issue 13.3: every task type of src/tasks is reachable from the controller YAML, a type built from
// YAML writes the same rows as the same task built in code, its mistakes name FILE:LINE:COL, and
// the tasks the controller acts on are found through a checked interface (a wrong id is refused).
#include "../tasks/task_test_support.hpp"
#include "config_error_support.hpp"
#include "panda_fixture.hpp"

#include <ahqp/io/controller_config.hpp>
#include <ahqp/tasks/cartesian_half_space_constraint.hpp>
#include <ahqp/tasks/cartesian_limits_constraint.hpp>
#include <ahqp/tasks/cartesian_motion_reduction_task.hpp>
#include <ahqp/tasks/chain_half_space_constraint.hpp>
#include <ahqp/tasks/clik_task.hpp>
#include <ahqp/tasks/joint_displacement_task.hpp>
#include <ahqp/tasks/joint_limits_constraint.hpp>
#include <ahqp/tasks/kinematic_loop_constraint.hpp>
#include <ahqp/tasks/manipulability_task.hpp>
#include <ahqp/tasks/obstacle_distance_task.hpp>
#include <ahqp/tasks/posture_task.hpp>
#include <ahqp/tasks/regularisation_task.hpp>
#include <ahqp/tasks/target_task.hpp>
#include <ahqp/tasks/torque_limits_constraint.hpp>
#include <ahqp/tasks/yield_task.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace ahqp::io {
namespace {

using controller::testing::panda;
using testing::error_of;

// One task type: its YAML entry (in the tasks list, without name) and the same task in code.
struct Case {
  std::string yaml;
  std::function<std::shared_ptr<tasks::Task>()> make;
};

tasks::HalfSpace plane(const Eigen::Vector3d& normal, double offset) {
  tasks::HalfSpace p;
  p.normal = normal;
  p.offset = offset;
  return p;
}

// Non-default values everywhere, so that a key the reader drops changes the rows.
std::map<std::string, Case> cases() {
  const robot::RobotModel& model = panda();
  const int n = model.num_joints();
  std::map<std::string, Case> c;
  c["clik"] = {"{type: clik, K_p: [1, 2, 3, 4, 5, 6]}", [] {
                 tasks::Vector6d K;
                 K << 1, 2, 3, 4, 5, 6;
                 return std::make_shared<tasks::ClikTask>(K, "t");
               }};
  c["target"] = {
      "{type: target, position: [0.5, 0.1, 0.3], K_t: 3, max_linear_speed: 0.2, "
      "max_angular_speed: 0.4, smoothing_time: 0.1, max_lead: 0.05}",
      [&model, n] {
        robot::RobotData data(model);
        robot::update(model, data, model.home(), Eigen::VectorXd::Zero(n));
        Eigen::Isometry3d X = robot::frame_pose(model, data, model.tool_frame());
        X.translation() << 0.5, 0.1, 0.3;
        tasks::TargetTaskSettings s;
        s.K_t = 3;
        s.max_linear_speed = 0.2;
        s.max_angular_speed = 0.4;
        s.smoothing_time = 0.1;
        s.max_lead = 0.05;
        return std::make_shared<tasks::TargetTask>(X, s, "t");
      }};
  c["yield"] = {"{type: yield, gain: 7}",
                [] { return std::make_shared<tasks::YieldTask>(7.0, "t"); }};
  c["posture"] = {"{type: posture, gain: 3, q_ref: [0.1, -0.5, 0.2, -2.0, 0.1, 1.5, 0.5]}", [] {
                    Eigen::VectorXd q(7);
                    q << 0.1, -0.5, 0.2, -2.0, 0.1, 1.5, 0.5;
                    return std::make_shared<tasks::PostureTask>(q, 3.0, "t");
                  }};
  c["regularisation"] = {
      "{type: regularisation, rho: 0.3, part: joint_velocity, mode: change}", [] {
        return std::make_shared<tasks::RegularisationTask>(
            0.3, tasks::RegularisedPart::kJointVelocity, tasks::RegularisationMode::kChange, "t");
      }};
  c["joint_limits"] = {
      "{type: joint_limits, braking_fraction: 0.8, braking_jerk_fraction: 0.4, "
      "scale: 0.9, tracking_error_max: 0.05}",
      [] {
        tasks::JointLimitsSettings s;
        s.braking_fraction = 0.8;
        s.braking_jerk_fraction = 0.4;
        s.scale = 0.9;
        s.tracking_error_max = 0.05;
        return std::make_shared<tasks::JointLimitsConstraint>(s, "t");
      }};
  c["cartesian_limits"] = {
      "{type: cartesian_limits, p_min: [0.2, -0.4, 0.1], p_max: [0.8, 0.4, 0.9], "
      "xdot_max: [0.5, 0.5, 0.5, 1, 1, 1], xddot_max: [5, 5, 5, 9, 9, 9], "
      "braking_fraction: 0.7}",
      [&model] {
        tasks::CartesianLimits l = controller::default_cartesian_limits(model);
        l.p_min << 0.2, -0.4, 0.1;
        l.p_max << 0.8, 0.4, 0.9;
        l.xdot_max << 0.5, 0.5, 0.5, 1, 1, 1;
        l.xddot_max << 5, 5, 5, 9, 9, 9;
        l.braking_fraction = 0.7;
        return std::make_shared<tasks::CartesianLimitsConstraint>(l, "t");
      }};
  c["torque_limits"] = {"{type: torque_limits, scale: 0.8}",
                        [] { return std::make_shared<tasks::TorqueLimitsConstraint>(0.8, "t"); }};
  // A non-unit normal in the file: the same half-space (0, 0, 2)ᵀ p ≤ 1.6 is z ≤ 0.8.
  c["cartesian_half_spaces"] = {
      "{type: cartesian_half_spaces, decel: 4, planes: [{normal: [0, 0, 2], offset: 1.6}, "
      "{normal: [-1, 0, 0], offset: -0.2}]}",
      [] {
        return std::make_shared<tasks::CartesianHalfSpaceConstraint>(
            std::vector<tasks::HalfSpace>{plane(Eigen::Vector3d::UnitZ(), 0.8),
                                          plane(-Eigen::Vector3d::UnitX(), -0.2)},
            4.0, "t");
      }};
  c["chain_half_spaces"] = {
      "{type: chain_half_spaces, gamma: 0.05, points: [{frame: link4}, {frame: tcp, offset: [0, "
      "0, 0.02]}], planes: [{normal: [0, 0, -1], offset: -0.05}]}",
      [&model, n] {
        std::vector<tasks::ChainPoint> points(2);
        points[0].frame = model.frame_id("link4");
        points[1].frame = model.frame_id("tcp");
        points[1].offset_F << 0, 0, 0.02;
        return std::make_shared<tasks::ChainHalfSpaceConstraint>(
            n, points, std::vector<tasks::HalfSpace>{plane(-Eigen::Vector3d::UnitZ(), -0.05)}, 0.05,
            "t");
      }};
  c["cartesian_reduction"] = {"{type: cartesian_reduction, reduction: acceleration, weight: 0.4}",
                              [] {
                                return std::make_shared<tasks::CartesianMotionReductionTask>(
                                    tasks::CartesianReduction::kAcceleration, 0.4, "t");
                              }};
  c["joint_displacement"] = {"{type: joint_displacement, weights: [3, 3, 2, 2, 1, 1, 0.5]}", [] {
                               Eigen::VectorXd w(7);
                               w << 3, 3, 2, 2, 1, 1, 0.5;
                               return std::make_shared<tasks::JointDisplacementTask>(w, "t");
                             }};
  c["kinematic_loop"] = {"{type: kinematic_loop, frames: [flange, tcp], rows: 6}", [&model, n] {
                           return std::make_shared<tasks::KinematicLoopConstraint>(
                               n, model.frame_id("flange"), model.frame_id("tcp"), 6, "t");
                         }};
  c["manipulability"] = {"{type: manipulability, gain: 0.5, rows: 3}",
                         [] { return std::make_shared<tasks::ManipulabilityTask>(0.5, 3, "t"); }};
  c["obstacle_distance"] = {
      "{type: obstacle_distance, safe_distance: 0.04, active_distance: 0.2, gain: 3, obstacles: "
      "[{centre: [0.4, 0.1, 0.4], radius: 0.05}, {centre: [0.3, -0.2, 0.5]}]}",
      [] {
        tasks::SphereObstacle a, b;
        a.centre << 0.4, 0.1, 0.4;
        a.radius = 0.05;
        b.centre << 0.3, -0.2, 0.5;
        return std::make_shared<tasks::ObstacleDistanceTask>(
            std::vector<tasks::SphereObstacle>{a, b}, 0.04, 0.2, 3.0, "t");
      }};
  return c;
}

// A stack holding the task under test beside the limits a configured stack must keep.
std::string stack_yaml(const std::string& type, const std::string& entry) {
  const bool is_joint = type == "joint_limits", is_box = type == "cartesian_limits",
             is_torque = type == "torque_limits";
  std::string yaml = "tasks:\n  - " + entry.substr(0, entry.size() - 1) + ", name: t}\n";
  std::string hard = "t";
  if (!is_joint) {
    yaml += "  - {name: j, type: joint_limits}\n";
    hard = is_box ? "j, t" : "j";
  }
  if (!is_box) {
    yaml += "  - {name: box, type: cartesian_limits}\n";
    hard += ", box";
  }
  std::string torque = is_torque ? "t" : "tq";
  if (!is_torque) yaml += "  - {name: tq, type: torque_limits}\n";
  yaml += "levels:\n  - {name: hard, tasks: [" + (is_joint ? std::string("t, box") : hard) +
          "]}\n  - {name: torque, tasks: [" + torque + "]}\n";
  if (!is_joint && !is_box && !is_torque) yaml += "  - {name: objective, tasks: [t]}\n";
  return yaml;
}

// The task's rows at a configuration of the model (its own kinematics in the context).
struct Rows {
  tasks::RowCounts counts;
  Eigen::MatrixXd A, C;
  Eigen::VectorXd b, lower, upper, coefficient, bound_lower, bound_upper;
  Eigen::VectorXi index;
};

Rows rows_of(tasks::Task& task, unsigned seed) {
  const robot::RobotModel& model = panda();
  const int n = model.num_joints();
  const tasks::VariableLayout layout{tasks::Layout::kAugmented, n, 6};
  std::mt19937 rng(seed);
  tasks::TickContext context = tasks::testing::random_context(rng, layout, model.limits());
  robot::RobotData data(model);
  Eigen::VectorXd q = model.home();
  q += tasks::testing::random_vector(rng, n, 0.2);
  context.q = q;
  robot::update(model, data, q, context.dq);
  context.model = &model;
  context.data = &data;
  context.X_Wa = robot::frame_pose(model, data, model.tool_frame());
  robot::frame_jacobian(model, data, model.tool_frame(), context.J);
  context.X_Wd_prev.translation() = context.X_Wa.translation() + Eigen::Vector3d(0.01, 0, 0);
  task.advance(context);
  tasks::testing::RowBuffers buffers(task, layout);
  buffers.write(task, context);
  return {task.row_counts(layout), buffers.A,     buffers.C,           buffers.b,
          buffers.lower,           buffers.upper, buffers.coefficient, buffers.bound_lower,
          buffers.bound_upper,     buffers.index};
}

TEST(TaskTypes, EveryTaskClassOfSrcTasksHasAYamlType) {
  // The task classes, read from the headers (a new class without a YAML type fails here).
  std::set<std::string> classes;
  const std::regex declaration(R"(class\s+(\w+)\s+(final\s+)?:\s*public\s+Task\b)");
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(AHQP_SOURCE_DIR) + "/include/ahqp/tasks")) {
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    for (std::sregex_iterator it(s.begin(), s.end(), declaration), end; it != end; ++it) {
      classes.insert((*it)[1]);
    }
  }
  EXPECT_EQ(classes.size(), 15u);
  const std::map<std::string, Case> all = cases();
  std::set<std::string> built;
  for (const auto& [type, c] : all) {
    const std::shared_ptr<tasks::Task> task = c.make();
    std::string name = typeid(*task).name();  // for the mapping only: the class's mangled name
    for (const std::string& cls : classes) {
      if (name.find(std::to_string(cls.size()) + cls) != std::string::npos) built.insert(cls);
    }
  }
  EXPECT_EQ(built, classes) << "a task class without a case (and YAML type) here";
  // The reader lists exactly these types for an unknown one.
  std::string message;
  try {
    parse_controller_config("tasks:\n  - {name: x, type: nope}\nlevels: []\n", "s.yaml", panda());
  } catch (const ConfigError& e) {
    message = e.what();
  }
  for (const auto& [type, c] : all) EXPECT_NE(message.find(type), std::string::npos) << type;
}

TEST(TaskTypes, EachTypeFromYamlWritesTheRowsOfTheSameTaskBuiltInCode) {
  for (const auto& [type, c] : cases()) {
    SCOPED_TRACE(type);
    ControllerConfig config;
    ASSERT_NO_THROW(config = parse_controller_config(stack_yaml(type, c.yaml), "s.yaml", panda()))
        << stack_yaml(type, c.yaml);
    const int id = config.stack->find_task("t");
    ASSERT_GE(id, 0);
    tasks::Task& from_yaml = config.stack->task(id);
    const std::shared_ptr<tasks::Task> in_code = c.make();
    EXPECT_EQ(typeid(from_yaml), typeid(*in_code));
    for (unsigned seed : {1u, 2u}) {
      const Rows a = rows_of(from_yaml, seed), b = rows_of(*in_code, seed);
      EXPECT_EQ(a.counts.equalities, b.counts.equalities);
      EXPECT_EQ(a.counts.inequalities, b.counts.inequalities);
      EXPECT_EQ(a.counts.bounds, b.counts.bounds);
      EXPECT_GT(a.counts.equalities + a.counts.inequalities + a.counts.bounds, 0);
      EXPECT_EQ(a.A, b.A);
      EXPECT_EQ(a.b, b.b);
      EXPECT_EQ(a.C, b.C);
      EXPECT_EQ(a.lower, b.lower);
      EXPECT_EQ(a.upper, b.upper);
      EXPECT_EQ(a.index, b.index);
      EXPECT_EQ(a.coefficient, b.coefficient);
      EXPECT_EQ(a.bound_lower, b.bound_lower);
      EXPECT_EQ(a.bound_upper, b.bound_upper);
    }
  }
}

TEST(TaskTypes, TheComparisonSeesAChangedParameter) {
  // The same comparison fails for a task built with one other value (so it can fail).
  const Case c = cases()["obstacle_distance"];
  std::string yaml = c.yaml;
  yaml.replace(yaml.find("gain: 3"), 7, "gain: 4");
  const ControllerConfig config =
      parse_controller_config(stack_yaml("obstacle_distance", yaml), "s.yaml", panda());
  const Rows a = rows_of(config.stack->task(config.stack->find_task("t")), 1);
  const Rows b = rows_of(*c.make(), 1);
  EXPECT_NE(a.b, b.b);
}

TEST(TaskTypes, MistakesInTheNewTypesNameTheFileLineAndColumn) {
  // The entry is line 2 of the file, after "  - ": its character k is at column k + 5. An error
  // points at the offending key (`at_value` false) or at its value.
  const auto expect = [](const std::string& type, const std::string& entry, const std::string& key,
                         bool at_value, const std::string& field, const std::string& what) {
    const std::size_t k = entry.find(key + ":");
    ASSERT_NE(k, std::string::npos);
    const std::size_t column = (at_value ? k + key.size() + 2 : k) + 5;
    const std::string where = "stack.yaml:2:" + std::to_string(column) + ": " + field + ":";
    const std::string message = error_of(stack_yaml(type, entry));
    EXPECT_EQ(message.rfind(where, 0), 0u)
        << type << ": " << message << " (expected " << where << ")";
    EXPECT_NE(message.find(what), std::string::npos) << type << ": " << message;
  };
  expect("cartesian_half_spaces", "{type: cartesian_half_spaces, plane: []}", "plane", false,
         "tasks[0].plane", "unknown key for a cartesian_half_spaces task");
  expect("cartesian_half_spaces",
         "{type: cartesian_half_spaces, planes: [{normal: [0, 0, 0], offset: 1}]}", "normal", true,
         "tasks[0].planes[0].normal", "non-zero");
  expect("chain_half_spaces",
         "{type: chain_half_spaces, points: [{frame: elbow}], planes: [{normal: [0, 0, 1], "
         "offset: 1}]}",
         "frame", true, "tasks[0].points[0].frame", "expected a frame");
  expect("chain_half_spaces",
         "{type: chain_half_spaces, gamma: 2, points: [{frame: tcp}], planes: [{normal: [0, 0, 1], "
         "offset: 1}]}",
         "gamma", true, "tasks[0].gamma", "expected a number");
  expect("cartesian_reduction", "{type: cartesian_reduction, reduction: jerk}", "reduction", true,
         "tasks[0].reduction", "velocity, acceleration");
  expect("joint_displacement", "{type: joint_displacement, weights: [1, 1]}", "weights", true,
         "tasks[0].weights", "7");
  expect("kinematic_loop", "{type: kinematic_loop, frames: [tcp]}", "frames", true,
         "tasks[0].frames", "two frame names");
  expect("kinematic_loop", "{type: kinematic_loop, frames: [tcp, flange], rows: 4}", "rows", true,
         "tasks[0].rows", "expected 3 or 6");
  expect("manipulability", "{type: manipulability, gain: -1}", "gain", true, "tasks[0].gain",
         ">= 0");
  expect("obstacle_distance",
         "{type: obstacle_distance, safe_distance: 0.2, active_distance: 0.1, obstacles: [{centre: "
         "[0, 0, 1]}]}",
         "active_distance", true, "tasks[0].active_distance", "above safe_distance");
  expect("obstacle_distance", "{type: obstacle_distance, obstacles: [{center: [0, 0, 1]}]}",
         "center", false, "tasks[0].obstacles[0].center", "unknown key");
}

TEST(TaskTypes, TheTasksTheControllerActsOnAreFoundByAQueryNotACast) {
  controller::DefaultStackIds ids;
  controller::Stack stack = controller::make_default_stack(panda(), {}, &ids);
  EXPECT_EQ(&stack.target_task(ids.target), stack.task(ids.target).as_target());
  EXPECT_NE(stack.task(ids.yield).as_yield(), nullptr);
  EXPECT_NE(stack.task(ids.posture).as_posture(), nullptr);
  EXPECT_NE(stack.task(ids.cartesian_limits).as_cartesian_limits(), nullptr);
  EXPECT_EQ(stack.task(ids.clik).as_target(), nullptr);
  EXPECT_EQ(stack.ids_of(&tasks::Task::as_target), std::vector<int>{ids.target});
  EXPECT_EQ(stack.ids_of(&tasks::Task::as_yield), std::vector<int>{ids.yield});
  EXPECT_EQ(stack.find(stack.num_tasks()), nullptr);
  EXPECT_EQ(stack.find(-1), nullptr);
  // A wrong id is an error naming it, not a cast.
  const auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message([&] { stack.target_task(ids.clik); }),
            "stack: task " + std::to_string(ids.clik) + " ('clik') is not a target task");
  EXPECT_NE(message([&] { stack.yield_task(99); }).find("no task with id 99"), std::string::npos);
  EXPECT_NE(message([&] { stack.half_spaces(ids.posture); }).find("not a Cartesian half-space"),
            std::string::npos);

  // The supervisor's tasks: a wrong role id is refused and changes nothing.
  controller::Controller controller(panda(), std::move(stack));
  EXPECT_NE(message([&] {
              controller.set_supervised_tasks({ids.clik}, ids.yield);
            }).find("('clik') is not a target task"),
            std::string::npos);
  EXPECT_NE(message([&] {
              controller.set_supervised_tasks({ids.target}, ids.target);
            }).find("is not a yield task"),
            std::string::npos);
  EXPECT_NE(message([&] { controller.set_supervised_tasks({42}, -1); }).find("no task with id 42"),
            std::string::npos);
  EXPECT_EQ(message([&] { controller.set_supervised_tasks({ids.target}, -1); }), "");
}

}  // namespace
}  // namespace ahqp::io
