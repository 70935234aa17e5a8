#include <ahqp/controller/cartesian_stiffness.hpp>
#include <ahqp/controller/default_stack.hpp>
#include <ahqp/io/controller_config.hpp>
#include <ahqp/tasks/cartesian_limits_constraint.hpp>
#include <ahqp/tasks/clik_task.hpp>
#include <ahqp/tasks/joint_limits_constraint.hpp>
#include <ahqp/tasks/posture_task.hpp>
#include <ahqp/tasks/regularisation_task.hpp>
#include <ahqp/tasks/target_task.hpp>
#include <ahqp/tasks/torque_limits_constraint.hpp>
#include <ahqp/tasks/yield_task.hpp>

#include "../yaml/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>

namespace ahqp::io {
namespace {

using yaml::Reader;

// The type names of the limit constraints (the hard levels) and of the objectives.
bool is_limit_type(const std::string& type) {
  return type == "joint_limits" || type == "cartesian_limits" || type == "torque_limits";
}

void read_supervisor(const Reader& r, const YAML::Node& node, controller::SupervisorSettings& s) {
  r.require_map(node, "supervisor");
  r.check_keys(node, "supervisor",
               {"enabled", "threshold", "release", "dwell_on", "dwell_off", "offset_time",
                "rest_rate", "offset_limit", "expect_lag"});
  if (node["enabled"]) s.enabled = r.boolean(node["enabled"], "supervisor.enabled");
  if (node["expect_lag"]) s.expect_lag = r.boolean(node["expect_lag"], "supervisor.expect_lag");
  if (node["threshold"]) s.threshold = r.number(node["threshold"], "supervisor.threshold", 0.0);
  if (node["release"]) s.release = r.number(node["release"], "supervisor.release", 0.0);
  if (node["dwell_on"]) s.dwell_on = r.number(node["dwell_on"], "supervisor.dwell_on", 0.0);
  if (node["dwell_off"]) s.dwell_off = r.number(node["dwell_off"], "supervisor.dwell_off", 0.0);
  for (const auto& [key, value] : {std::pair<const char*, double*>{"offset_time", &s.offset_time},
                                   {"rest_rate", &s.rest_rate},
                                   {"offset_limit", &s.offset_limit}}) {
    if (node[key]) *value = r.number(node[key], std::string("supervisor.") + key, 0.0);
  }
  if (!s.valid()) r.fail(node, "supervisor", "expected 0 <= release < threshold");
}

std::shared_ptr<tasks::Task> read_task(const Reader& r, const YAML::Node& node,
                                       const std::string& field, const std::string& name,
                                       const robot::RobotModel& model, double dt, bool& active,
                                       std::string& type) {
  const int n = model.num_joints();
  type = r.text(r.require(node, "type", field, "a task type"), field + ".type");
  const double gain_max = bounds::kGainTimesDtMax / dt;  // first-order gains, 1/s
  active = true;
  auto common = [&](std::initializer_list<const char*> extra) {
    std::vector<const char*> keys{"name", "type", "active"};
    keys.insert(keys.end(), extra.begin(), extra.end());
    for (const auto& entry : node) {
      const std::string key = entry.first.as<std::string>();
      bool known = false;
      std::string list;
      for (const char* k : keys) {
        known = known || key == k;
        list += list.empty() ? k : std::string(", ") + k;
      }
      if (!known)
        r.fail(entry.first, field + "." + key,
               "unknown key for a " + type + " task (expected one of: " + list + ")");
    }
    if (node["active"]) active = r.boolean(node["active"], field + ".active");
  };
  auto get = [&](const char* key, double fallback, double min, double max = Reader::kInf) {
    return node[key] ? r.number(node[key], field + "." + key, min, max) : fallback;
  };
  // A scale or fraction in (0, 1]: 1 is the robot's own limit, more would loosen it.
  auto fraction = [&](const char* key, double fallback) {
    return node[key] ? r.number_above(node[key], field + "." + key, 0.0, bounds::kScaleMax)
                     : fallback;
  };
  // A hard-limit piece cannot be switched off from a file.
  auto piece_on = [&](const char* key) {
    if (node[key] && !r.boolean(node[key], field + "." + key)) {
      r.fail(node[key], field + "." + key,
             "expected true (a hard limit cannot be switched off by configuration)");
    }
  };
  if (type == "clik") {
    common({"K_p"});
    tasks::Vector6d K_p = tasks::Vector6d::Constant(10.0);
    if (node["K_p"]) K_p = r.vector(node["K_p"], field + ".K_p", 6, 0.0, gain_max);
    return std::make_shared<tasks::ClikTask>(K_p, name);
  }
  if (type == "target") {
    common(
        {"position", "K_t", "max_linear_speed", "max_angular_speed", "smoothing_time", "max_lead"});
    robot::RobotData data(model);
    robot::update(model, data, model.home(), Eigen::VectorXd::Zero(n));
    Eigen::Isometry3d X = robot::frame_pose(model, data, model.tool_frame());
    if (node["position"]) X.translation() = r.vector(node["position"], field + ".position", 3);
    tasks::TargetTaskSettings s;
    s.K_t = get("K_t", s.K_t, 0.0, gain_max);
    s.max_linear_speed = get("max_linear_speed", s.max_linear_speed, 0.0);
    s.max_angular_speed = get("max_angular_speed", s.max_angular_speed, 0.0);
    s.smoothing_time = get("smoothing_time", s.smoothing_time, 0.0);
    s.max_lead = get("max_lead", s.max_lead, 0.0);
    return std::make_shared<tasks::TargetTask>(X, s, name);
  }
  if (type == "yield") {
    common({"gain"});
    return std::make_shared<tasks::YieldTask>(get("gain", 5.0, 0.0, gain_max), name);
  }
  if (type == "posture") {
    common({"gain", "q_ref"});
    Eigen::VectorXd q_ref = model.home();
    if (node["q_ref"]) q_ref = r.vector(node["q_ref"], field + ".q_ref", n);
    return std::make_shared<tasks::PostureTask>(q_ref, get("gain", 2.0, 0.0, gain_max), name);
  }
  if (type == "regularisation") {
    common({"rho", "part", "mode"});
    tasks::RegularisedPart part = tasks::RegularisedPart::kBoth;
    if (node["part"]) {
      const std::string p = r.text(node["part"], field + ".part");
      if (p == "joint_velocity") {
        part = tasks::RegularisedPart::kJointVelocity;
      } else if (p == "cartesian_velocity") {
        part = tasks::RegularisedPart::kCartesianVelocity;
      } else if (p != "both") {
        r.fail(node["part"], field + ".part",
               "expected joint_velocity, cartesian_velocity or both");
      }
    }
    tasks::RegularisationMode mode = tasks::RegularisationMode::kMagnitude;
    if (node["mode"]) {
      const std::string m = r.text(node["mode"], field + ".mode");
      if (m == "change") {
        mode = tasks::RegularisationMode::kChange;
      } else if (m != "magnitude") {
        r.fail(node["mode"], field + ".mode", "expected magnitude or change");
      }
    }
    return std::make_shared<tasks::RegularisationTask>(get("rho", 1e-2, 0.0), part, mode, name);
  }
  if (type == "joint_limits") {
    common({"position", "velocity", "acceleration", "jerk", "braking_fraction",
            "braking_jerk_fraction", "scale", "tracking_error_max"});
    tasks::JointLimitsSettings s;
    for (const char* piece : {"position", "velocity", "acceleration", "jerk"}) piece_on(piece);
    s.braking_fraction = fraction("braking_fraction", s.braking_fraction);
    s.braking_jerk_fraction = fraction("braking_jerk_fraction", s.braking_jerk_fraction);
    s.scale = fraction("scale", s.scale);
    s.tracking_error_max = get("tracking_error_max", s.tracking_error_max, 0.0);
    return std::make_shared<tasks::JointLimitsConstraint>(s, name);
  }
  if (type == "cartesian_limits") {
    common({"p_min", "p_max", "xdot_max", "xddot_max", "braking_fraction"});
    tasks::CartesianLimits c = controller::default_cartesian_limits(model);
    if (node["p_min"]) c.p_min = r.vector(node["p_min"], field + ".p_min", 3);
    if (node["p_max"]) c.p_max = r.vector(node["p_max"], field + ".p_max", 3);
    // The tool's speed limits of the robot (limits file) are the ceiling of xdot_max.
    const double v_max = model.limits().tool_linear_velocity_max;
    const double w_max = model.limits().tool_angular_velocity_max;
    if (node["xdot_max"]) {
      c.xdot_max = r.vector(node["xdot_max"], field + ".xdot_max", 6, 0.0);
      for (int i = 0; i < 6; ++i) {
        const double cap = i < 3 ? v_max : w_max;
        if (cap > 0.0 && c.xdot_max(i) > cap) {
          r.fail(node["xdot_max"][i], field + ".xdot_max[" + std::to_string(i) + "]",
                 "expected a number <= " + yaml::format_number(cap) + " (the robot's tool " +
                     (i < 3 ? "linear" : "angular") + " velocity limit), got " +
                     yaml::format_number(c.xdot_max(i)));
        }
      }
    }
    if (node["xddot_max"]) c.xddot_max = r.vector(node["xddot_max"], field + ".xddot_max", 6, 0.0);
    c.braking_fraction = fraction("braking_fraction", c.braking_fraction);
    if ((c.p_min.array() > c.p_max.array()).any()) {
      r.fail(node, field, "expected p_min <= p_max componentwise");
    }
    return std::make_shared<tasks::CartesianLimitsConstraint>(c, name);
  }
  if (type == "torque_limits") {
    common({"scale"});
    return std::make_shared<tasks::TorqueLimitsConstraint>(fraction("scale", 1.0), name);
  }
  r.fail(node["type"], field + ".type",
         "expected one of: clik, target, yield, posture, regularisation, joint_limits, "
         "cartesian_limits, torque_limits");
}

}  // namespace

namespace {

// A configured stack keeps the robot's limits above every objective: its first level holds the
// joint limits (and, with the augmented layout, the x_d box), and the torque rows come before the
// first objective. `all` holds each task's type and level (-1: in no level).
void check_hard_levels(const Reader& r, const YAML::Node& levels,
                       const tasks::VariableLayout& layout,
                       const std::vector<std::pair<std::string, int>>& all) {
  int first_objective = static_cast<int>(levels.size());
  for (const auto& [type, level] : all) {
    if (level >= 0 && !is_limit_type(type)) first_objective = std::min(first_objective, level);
  }
  const auto level_of = [&](const char* wanted) {
    int found = -1;
    for (const auto& [type, level] : all) {
      if (type == wanted && level >= 0 && (found < 0 || level < found)) found = level;
    }
    return found;
  };
  const std::string hard_name = levels[0]["name"] ? levels[0]["name"].Scalar() : "levels[0]";
  if (level_of("joint_limits") != 0) {
    r.fail(levels[0], "levels[0]",
           "the first level ('" + hard_name +
               "') must hold a joint_limits task (the hard level; a stack cannot drop it)");
  }
  if (layout.augmented() && level_of("cartesian_limits") != 0) {
    r.fail(levels[0], "levels[0]",
           "the first level ('" + hard_name +
               "') must hold a cartesian_limits task with the augmented layout (the x_d box and "
               "speed limits)");
  }
  const int torque = level_of("torque_limits");
  if (torque < 0 || torque > first_objective) {
    const YAML::Node at = first_objective < static_cast<int>(levels.size())
                              ? levels[static_cast<std::size_t>(first_objective)]
                              : levels;
    r.fail(at, "levels",
           "expected a torque_limits task in a level above the first objective (the torque rows "
           "(19) hold before any task)");
  }
  for (const auto& [type, level] : all) {
    if (is_limit_type(type) && level > first_objective) {
      r.fail(levels[static_cast<std::size_t>(level)], "levels[" + std::to_string(level) + "]",
             "a " + type + " task must be in a level above every objective");
    }
  }
}

ControllerConfig parse_checked(const std::string& yaml, const std::string& source,
                               const robot::RobotModel& model) {
  const Reader r(source);
  const YAML::Node root = r.parse(yaml);
  const int n = model.num_joints();
  r.require_map(root, "(document)");
  r.check_keys(root, "",
               {"layout", "m", "dt", "fade_time", "gains", "supervisor", "tasks", "levels"});
  ControllerConfig config;
  controller::ControllerSettings& settings = config.settings;
  tasks::VariableLayout layout{tasks::Layout::kAugmented, n, 6};
  if (root["layout"]) {
    const std::string name = r.text(root["layout"], "layout");
    if (name == "classical") {
      layout.layout = tasks::Layout::kClassical;
    } else if (name != "augmented") {
      r.fail(root["layout"], "layout", "expected augmented or classical");
    }
  }
  if (root["m"]) {
    const double m = r.number(root["m"], "m");
    if (m != 3.0 && m != 6.0) r.fail(root["m"], "m", "expected 3 or 6");
    layout.m = static_cast<int>(m);
  }
  if (root["dt"]) settings.dt = r.number(root["dt"], "dt", 1e-6, 1.0);
  const double fade_time = root["fade_time"] ? r.number(root["fade_time"], "fade_time", 0.0) : 0.5;
  if (root["gains"]) {
    const YAML::Node gains = root["gains"];
    r.require_map(gains, "gains");
    r.check_keys(gains, "gains",
                 {"K_qp", "K_qd", "cartesian_stiffness", "damping_ratio", "fit_poses"});
    if (!gains["cartesian_stiffness"] && (gains["damping_ratio"] || gains["fit_poses"])) {
      r.fail(gains[gains["damping_ratio"] ? "damping_ratio" : "fit_poses"], "gains",
             "damping_ratio and fit_poses go with cartesian_stiffness");
    }
    if (gains["K_qp"] && gains["cartesian_stiffness"]) {
      r.fail(gains["cartesian_stiffness"], "gains.cartesian_stiffness",
             "expected either K_qp or cartesian_stiffness, not both");
    }
    if (gains["K_qp"]) {
      settings.K_qp = r.vector(gains["K_qp"], "gains.K_qp", n, 0.0, bounds::kJointStiffnessMax);
    }
    if (gains["cartesian_stiffness"]) {
      // The diagonal joint stiffness that best realises this Cartesian stiffness (6 numbers: the
      // pose; 3: the position only).
      const YAML::Node stiffness = gains["cartesian_stiffness"];
      const Eigen::VectorXd k = r.vector(stiffness, "gains.cartesian_stiffness", -1);
      if (k.size() != 3 && k.size() != 6) {
        r.fail(stiffness, "gains.cartesian_stiffness",
               "expected 6 numbers (N/m x3, N·m/rad x3) or 3 (N/m, the position only)");
      }
      for (int i = 0; i < static_cast<int>(k.size()); ++i) {
        const int part = i < 3 ? 0 : 1;
        r.number(stiffness[i], "gains.cartesian_stiffness[" + std::to_string(i) + "]",
                 bounds::kCartesianStiffnessMin[part], bounds::kCartesianStiffnessMax[part]);
      }
      // Fitted at the home pose or along fit_poses, inside the configuration's gain bounds; the
      // joints K_x leaves free keep the robot folder's stiffness.
      std::vector<Eigen::VectorXd> poses;
      if (gains["fit_poses"]) {
        const YAML::Node list = gains["fit_poses"];
        if (!list.IsSequence() || list.size() == 0) {
          r.fail(list, "gains.fit_poses", "expected a list of joint configurations");
        }
        for (std::size_t p = 0; p < list.size(); ++p) {
          const std::string field = "gains.fit_poses[" + std::to_string(p) + "]";
          poses.push_back(r.vector(list[p], field, n, model.limits().q_min.minCoeff(),
                                   model.limits().q_max.maxCoeff()));
        }
      } else {
        poses.push_back(model.home());
      }
      controller::JointStiffnessFitSettings fit_settings;
      fit_settings.K_max = Eigen::VectorXd::Constant(n, bounds::kJointStiffnessMax);
      fit_settings.D_max = Eigen::VectorXd::Constant(n, bounds::kJointDampingMax);
      if (model.description().stiffness.size() == n) {
        fit_settings.K_default = model.description().stiffness;
      }
      fit_settings.damping_ratio =
          gains["damping_ratio"]
              ? r.number(gains["damping_ratio"], "gains.damping_ratio", 0.05, 5.0)
              : 0.0;
      const controller::JointStiffnessFit fit =
          controller::fit_joint_gains(model, poses, k.asDiagonal().toDenseMatrix(), fit_settings);
      if (!fit.ok) r.fail(stiffness, "gains.cartesian_stiffness", fit.message);
      settings.K_qp = fit.K_qp;
      if (fit.K_qd.size() == n && !gains["K_qd"]) settings.K_qd = fit.K_qd;
    }
    if (gains["K_qd"]) {
      settings.K_qd = r.vector(gains["K_qd"], "gains.K_qd", n, 0.0, bounds::kJointDampingMax);
    }
  }
  if (root["supervisor"]) read_supervisor(r, root["supervisor"], settings.supervisor);

  if (!root["tasks"] && !root["levels"]) {
    controller::DefaultStackOptions options;
    options.layout = layout.layout;
    options.m = layout.m;
    options.fade_time = fade_time;
    config.stack =
        std::make_unique<controller::Stack>(controller::make_default_stack(model, options));
  } else {
    if (!root["tasks"] || !root["levels"]) {
      r.fail(root, root["tasks"] ? "levels" : "tasks",
             "expected both tasks and levels (or neither, for the default stack)");
    }
    const YAML::Node task_list = root["tasks"];
    if (!task_list.IsSequence()) r.fail(task_list, "tasks", "expected a list of tasks");
    struct Entry {
      std::shared_ptr<tasks::Task> task;
      bool active;
      int level = -1;
      std::string type;
    };
    std::map<std::string, Entry> tasks;
    std::vector<std::string> order;
    for (std::size_t i = 0; i < task_list.size(); ++i) {
      const std::string field = "tasks[" + std::to_string(i) + "]";
      const YAML::Node node = task_list[i];
      r.require_map(node, field);
      const std::string name =
          r.text(r.require(node, "name", field, "a task name"), field + ".name");
      if (tasks.count(name) != 0)
        r.fail(node["name"], field + ".name", "duplicate task name '" + name + "'");
      bool active = true;
      std::string type;
      auto task = read_task(r, node, field, name, model, settings.dt, active, type);
      if (!active && is_limit_type(type)) {
        r.fail(node["active"], field + ".active",
               "expected true (a " + type + " task is a hard limit; it cannot start inactive)");
      }
      tasks[name] = {task, active, -1, type};
      order.push_back(name);
    }
    const YAML::Node level_list = root["levels"];
    if (!level_list.IsSequence() || level_list.size() == 0) {
      r.fail(level_list, "levels", "expected a non-empty list of levels");
    }
    config.stack = std::make_unique<controller::Stack>(layout, fade_time);
    for (std::size_t k = 0; k < level_list.size(); ++k) {
      const std::string field = "levels[" + std::to_string(k) + "]";
      const YAML::Node node = level_list[k];
      r.require_map(node, field);
      r.check_keys(node, field, {"name", "tasks"});
      const std::string name =
          r.text(r.require(node, "name", field, "a level name"), field + ".name");
      const int level = config.stack->add_level(name);
      if (level < 0) r.fail(node["name"], field + ".name", "duplicate level name '" + name + "'");
      const YAML::Node members = r.require(node, "tasks", field, "a list of task names");
      if (!members.IsSequence()) r.fail(members, field + ".tasks", "expected a list of task names");
      for (std::size_t j = 0; j < members.size(); ++j) {
        const std::string member_field = field + ".tasks[" + std::to_string(j) + "]";
        const std::string task_name = r.text(members[j], member_field);
        auto found = tasks.find(task_name);
        if (found == tasks.end()) {
          r.fail(members[j], member_field,
                 "names a missing task '" + task_name + "' (not in tasks)");
        }
        if (found->second.level >= 0) {
          r.fail(members[j], member_field, "task '" + task_name + "' is already in a level");
        }
        found->second.level = level;
      }
    }
    std::vector<std::pair<std::string, int>> placed;
    for (const std::string& task_name : order) {
      placed.emplace_back(tasks[task_name].type, tasks[task_name].level);
    }
    check_hard_levels(r, level_list, layout, placed);
    // Tasks are added in the order of the tasks list (the row order within a level).
    for (const std::string& name : order) {
      const Entry& e = tasks[name];
      config.stack->add_task(e.task, e.level, e.active);
    }
  }
  // Gains the file does not give are the robot folder's (robot.yaml).
  if (settings.K_qp.size() == 0) settings.K_qp = model.description().stiffness;
  if (settings.K_qd.size() == 0) settings.K_qd = model.description().damping;
  const controller::ControllerError error = settings.validate(n);
  if (error != controller::ControllerError::kNone) {
    // Lengths and signs of given gains were checked above; this is a model without defaults.
    const YAML::Node gains = root["gains"];
    r.fail(gains ? gains : root, "gains",
           std::string("expected K_qp and K_qd with ") + std::to_string(n) +
               " entries each for this model (" + std::string(controller::to_string(error)) + ")");
  }
  return config;
}

}  // namespace

ControllerConfig parse_controller_config(const std::string& yaml, const std::string& source,
                                         const robot::RobotModel& model) {
  try {
    return parse_checked(yaml, source, model);
  } catch (const yaml::Error& e) {
    throw ConfigError(e.what());
  } catch (const YAML::Exception& e) {  // e.g. a node used as a map that is not one
    std::string where = source;
    if (e.mark.line >= 0) {
      where += ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
    }
    throw ConfigError(yaml::single_line(where + ": " + e.msg));
  }
}

ControllerConfig load_controller_config(const std::filesystem::path& file,
                                        const robot::RobotModel& model) {
  std::ifstream in(file);
  if (!in || !std::filesystem::is_regular_file(file)) {
    throw ConfigError(file.string() + ": cannot read the file");
  }
  std::stringstream text;
  text << in.rdbuf();
  return parse_controller_config(text.str(), file.string(), model);
}

}  // namespace ahqp::io
