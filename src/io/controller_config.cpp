#include <ahqp/controller/cartesian_stiffness.hpp>
#include <ahqp/controller/default_stack.hpp>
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

#include "../yaml/yaml_reader.hpp"
#include "supervisor_section.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>
#include <tuple>
#include <utility>

namespace ahqp::io {
namespace {

using yaml::Reader;

// What a task type's factory reads its keys with: the task's node, its field name ("tasks[2]")
// and the checks every reader shares (src/yaml/yaml_reader.hpp: FILE:LINE:COL: FIELD: ...).
struct TaskInput {
  const Reader& r;
  const YAML::Node& node;
  const std::string& field;
  const std::string& name;
  const robot::RobotModel& model;
  double dt;

  std::string at(const char* key) const { return field + "." + key; }
  bool has(const char* key) const { return static_cast<bool>(node[key]); }
  int n() const { return model.num_joints(); }
  /// First-order gains (1/s): K Δt ≤ 1 (bounds::kGainTimesDtMax).
  double gain_max() const { return bounds::kGainTimesDtMax / dt; }
  double number(const char* key, double fallback, double min, double max = Reader::kInf) const {
    return has(key) ? r.number(node[key], at(key), min, max) : fallback;
  }
  /// A scale or fraction in (0, 1]: 1 is the robot's own limit, more would loosen it.
  double fraction(const char* key, double fallback) const {
    return has(key) ? r.number_above(node[key], at(key), 0.0, bounds::kScaleMax) : fallback;
  }
  Eigen::VectorXd vector(const char* key, int size, double min = -Reader::kInf,
                         double max = Reader::kInf) const {
    return r.vector(node[key], at(key), size, min, max);
  }
  /// 3 or 6 (Cartesian rows: linear only, or linear and angular).
  int rows(const char* key, int fallback) const {
    if (!has(key)) return fallback;
    const double rows = r.number(node[key], at(key));
    if (rows != 3.0 && rows != 6.0) r.fail(node[key], at(key), "expected 3 or 6");
    return static_cast<int>(rows);
  }
  /// A hard-limit piece cannot be switched off from a file.
  void piece_on(const char* key) const {
    if (has(key) && !r.boolean(node[key], at(key))) {
      r.fail(node[key], at(key),
             "expected true (a hard limit cannot be switched off by configuration)");
    }
  }
  /// A frame (site or body) of the robot model, by name.
  int frame(const YAML::Node& value, const std::string& value_field) const {
    const std::string frame = r.text(value, value_field);
    const int id = model.find_frame(frame);
    if (id < 0) {
      r.fail(value, value_field,
             "expected a frame (site or body) of the robot model " + model.name() + ", got '" +
                 frame + "'");
    }
    return id;
  }
  /// A required non-empty list at `key`.
  YAML::Node list(const char* key, const char* what) const {
    const YAML::Node items = r.require(node, key, field, what);
    if (!items.IsSequence() || items.size() == 0)
      r.fail(items, at(key), std::string("expected ") + what);
    return items;
  }
  /// Planes nᵀ p ≤ offset: [{normal: [x, y, z], offset: h}, ...]; the normal is scaled to unit
  /// length (with the offset, the same half-space).
  std::vector<tasks::HalfSpace> planes(const char* key) const {
    const YAML::Node items = list(key, "a non-empty list of planes {normal: [x, y, z], offset: m}");
    std::vector<tasks::HalfSpace> planes;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string item = Reader::index(at(key), i);
      r.check_keys(items[i], item, {"normal", "offset"});
      const Eigen::Vector3d normal =
          r.vector(r.require(items[i], "normal", item, "a normal [x, y, z]"), item + ".normal", 3);
      const double length = normal.norm();
      if (!(length > 1e-9))
        r.fail(items[i]["normal"], item + ".normal", "expected a non-zero vector");
      tasks::HalfSpace plane;
      plane.normal = normal / length;
      plane.offset =
          r.number(r.require(items[i], "offset", item, "an offset (m)"), item + ".offset") / length;
      planes.push_back(plane);
    }
    return planes;
  }
};

// One task type of the configuration: its `type` name, the keys it takes beyond name, type and
// active, whether it is one of the robot's hard limits (first level, always active), and the
// factory that reads those keys. A new task type is one entry of task_types().
struct TaskType {
  const char* type;
  std::vector<const char*> keys;
  bool limit;
  std::shared_ptr<tasks::Task> (*make)(const TaskInput& in);
};

const std::vector<TaskType>& task_types() {
  static const std::vector<TaskType> table = {
      {"clik",
       {"K_p"},
       false,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         tasks::Vector6d K_p = tasks::Vector6d::Constant(10.0);
         if (in.has("K_p")) K_p = in.vector("K_p", 6, 0.0, in.gain_max());
         return std::make_shared<tasks::ClikTask>(K_p, in.name);
       }},
      {"target",
       {"position", "K_t", "max_linear_speed", "max_angular_speed", "smoothing_time",
        "smoothing_stages", "max_lead", "lead_time"},
       false,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         robot::RobotData data(in.model);
         robot::update(in.model, data, in.model.home(), Eigen::VectorXd::Zero(in.n()));
         Eigen::Isometry3d X = robot::frame_pose(in.model, data, in.model.tool_frame());
         if (in.has("position")) X.translation() = in.vector("position", 3);
         tasks::TargetTaskSettings s;
         s.K_t = in.number("K_t", s.K_t, 0.0, in.gain_max());
         s.max_linear_speed = in.number("max_linear_speed", s.max_linear_speed, 0.0);
         s.max_angular_speed = in.number("max_angular_speed", s.max_angular_speed, 0.0);
         s.smoothing_time = in.number("smoothing_time", s.smoothing_time, 0.0);
         s.max_lead = in.number("max_lead", s.max_lead, 0.0);
         s.lead_time = in.number("lead_time", s.lead_time, 0.0);
         const double stages = in.number("smoothing_stages", s.smoothing_stages, 1.0, 2.0);
         if (stages != 1.0 && stages != 2.0)
           in.r.fail(in.node["smoothing_stages"], in.at("smoothing_stages"), "must be 1 or 2");
         s.smoothing_stages = static_cast<int>(stages);
         return std::make_shared<tasks::TargetTask>(X, s, in.name);
       }},
      {"yield",
       {"gain"},
       false,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         return std::make_shared<tasks::YieldTask>(in.number("gain", 5.0, 0.0, in.gain_max()),
                                                   in.name);
       }},
      {"posture",
       {"gain", "q_ref"},
       false,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         Eigen::VectorXd q_ref = in.model.home();
         if (in.has("q_ref")) q_ref = in.vector("q_ref", in.n());
         return std::make_shared<tasks::PostureTask>(
             q_ref, in.number("gain", 2.0, 0.0, in.gain_max()), in.name);
       }},
      {"regularisation",
       {"rho", "part", "mode"},
       false,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         const auto part =
             in.has("part")
                 ? in.r.choice(in.node["part"], in.at("part"),
                               {std::pair{"joint_velocity", tasks::RegularisedPart::kJointVelocity},
                                {"cartesian_velocity", tasks::RegularisedPart::kCartesianVelocity},
                                {"both", tasks::RegularisedPart::kBoth}})
                 : tasks::RegularisedPart::kBoth;
         const auto mode =
             in.has("mode")
                 ? in.r.choice(in.node["mode"], in.at("mode"),
                               {std::pair{"magnitude", tasks::RegularisationMode::kMagnitude},
                                {"change", tasks::RegularisationMode::kChange}})
                 : tasks::RegularisationMode::kMagnitude;
         return std::make_shared<tasks::RegularisationTask>(in.number("rho", 1e-2, 0.0), part, mode,
                                                            in.name);
       }},
      {"joint_limits",
       {"position", "velocity", "acceleration", "jerk", "braking_fraction", "braking_jerk_fraction",
        "scale", "tracking_error_max"},
       true,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         tasks::JointLimitsSettings s;
         for (const char* piece : {"position", "velocity", "acceleration", "jerk"})
           in.piece_on(piece);
         s.braking_fraction = in.fraction("braking_fraction", s.braking_fraction);
         s.braking_jerk_fraction = in.fraction("braking_jerk_fraction", s.braking_jerk_fraction);
         s.scale = in.fraction("scale", s.scale);
         s.tracking_error_max = in.number("tracking_error_max", s.tracking_error_max, 0.0);
         return std::make_shared<tasks::JointLimitsConstraint>(s, in.name);
       }},
      {"cartesian_limits",
       {"p_min", "p_max", "xdot_max", "xddot_max", "braking_fraction"},
       true,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         const Reader& r = in.r;
         tasks::CartesianLimits c = controller::default_cartesian_limits(in.model);
         if (in.has("p_min")) c.p_min = in.vector("p_min", 3);
         if (in.has("p_max")) c.p_max = in.vector("p_max", 3);
         // The tool's speed limits of the robot (limits file) are the ceiling of xdot_max.
         const double v_max = in.model.limits().tool_linear_velocity_max;
         const double w_max = in.model.limits().tool_angular_velocity_max;
         if (in.has("xdot_max")) {
           c.xdot_max = in.vector("xdot_max", 6, 0.0);
           for (int i = 0; i < 6; ++i) {
             const double cap = i < 3 ? v_max : w_max;
             if (cap > 0.0 && c.xdot_max(i) > cap) {
               r.fail(in.node["xdot_max"][i], in.at("xdot_max") + "[" + std::to_string(i) + "]",
                      "expected a number <= " + yaml::format_number(cap) + " (the robot's tool " +
                          (i < 3 ? "linear" : "angular") + " velocity limit), got " +
                          yaml::format_number(c.xdot_max(i)));
             }
           }
         }
         if (in.has("xddot_max")) c.xddot_max = in.vector("xddot_max", 6, 0.0);
         c.braking_fraction = in.fraction("braking_fraction", c.braking_fraction);
         if ((c.p_min.array() > c.p_max.array()).any()) {
           r.fail(in.node, in.field, "expected p_min <= p_max componentwise");
         }
         return std::make_shared<tasks::CartesianLimitsConstraint>(c, in.name);
       }},
      {"torque_limits",
       {"scale"},
       true,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         return std::make_shared<tasks::TorqueLimitsConstraint>(in.fraction("scale", 1.0), in.name);
       }},
      {"cartesian_half_spaces",
       {"planes", "decel"},
       false,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         return std::make_shared<tasks::CartesianHalfSpaceConstraint>(
             in.planes("planes"), in.number("decel", 6.5, 1e-6), in.name);
       }},
      {"chain_half_spaces",
       {"points", "planes", "gamma"},
       false,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         const YAML::Node items =
             in.list("points", "a non-empty list of points {frame: name, offset: [x, y, z]}");
         std::vector<tasks::ChainPoint> points;
         for (std::size_t i = 0; i < items.size(); ++i) {
           const std::string item = Reader::index(in.at("points"), i);
           in.r.check_keys(items[i], item, {"frame", "offset"});
           tasks::ChainPoint point;
           point.frame =
               in.frame(in.r.require(items[i], "frame", item, "a frame name"), item + ".frame");
           if (items[i]["offset"])
             point.offset_F = in.r.vector(items[i]["offset"], item + ".offset", 3);
           points.push_back(point);
         }
         const double gamma =
             in.has("gamma") ? in.r.number_above(in.node["gamma"], in.at("gamma"), 0.0, 1.0) : 0.01;
         return std::make_shared<tasks::ChainHalfSpaceConstraint>(
             in.n(), points, in.planes("planes"), gamma, in.name);
       }},
      {"cartesian_reduction",
       {"reduction", "weight"},
       false,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         const auto reduction =
             in.has("reduction")
                 ? in.r.choice(in.node["reduction"], in.at("reduction"),
                               {std::pair{"velocity", tasks::CartesianReduction::kVelocity},
                                {"acceleration", tasks::CartesianReduction::kAcceleration}})
                 : tasks::CartesianReduction::kVelocity;
         return std::make_shared<tasks::CartesianMotionReductionTask>(
             reduction, in.number("weight", 1.0, 0.0), in.name);
       }},
      {"joint_displacement",
       {"weights"},
       false,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         Eigen::VectorXd weights = Eigen::VectorXd::Ones(in.n());
         if (in.has("weights")) weights = in.vector("weights", in.n(), 0.0);
         return std::make_shared<tasks::JointDisplacementTask>(weights, in.name);
       }},
      {"kinematic_loop",
       {"frames", "rows"},
       false,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         const YAML::Node frames = in.r.require(in.node, "frames", in.field, "two frame names");
         if (!frames.IsSequence() || frames.size() != 2) {
           in.r.fail(frames, in.at("frames"), "expected two frame names [frame_1, frame_2]");
         }
         const int frame_1 = in.frame(frames[0], in.at("frames") + "[0]");
         const int frame_2 = in.frame(frames[1], in.at("frames") + "[1]");
         return std::make_shared<tasks::KinematicLoopConstraint>(in.n(), frame_1, frame_2,
                                                                 in.rows("rows", 3), in.name);
       }},
      {"manipulability",
       {"gain", "rows"},
       false,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         return std::make_shared<tasks::ManipulabilityTask>(in.number("gain", 1.0, 0.0),
                                                            in.rows("rows", 6), in.name);
       }},
      {"obstacle_distance",
       {"obstacles", "safe_distance", "active_distance", "gain"},
       false,
       [](const TaskInput& in) -> std::shared_ptr<tasks::Task> {
         const YAML::Node items =
             in.list("obstacles", "a non-empty list of spheres {centre: [x, y, z], radius: m}");
         std::vector<tasks::SphereObstacle> obstacles;
         for (std::size_t i = 0; i < items.size(); ++i) {
           const std::string item = Reader::index(in.at("obstacles"), i);
           in.r.check_keys(items[i], item, {"centre", "radius"});
           tasks::SphereObstacle sphere;
           sphere.centre = in.r.vector(in.r.require(items[i], "centre", item, "a centre [x, y, z]"),
                                       item + ".centre", 3);
           if (items[i]["radius"])
             sphere.radius = in.r.number(items[i]["radius"], item + ".radius", 0.0);
           obstacles.push_back(sphere);
         }
         const double safe = in.number("safe_distance", 0.05, 0.0);
         const double active = in.number("active_distance", 0.15, 0.0);
         if (!(active > safe)) {
           in.r.fail(in.has("active_distance") ? in.node["active_distance"] : in.node,
                     in.at("active_distance"),
                     "expected a distance above safe_distance (" + yaml::format_number(safe) + ")");
         }
         return std::make_shared<tasks::ObstacleDistanceTask>(
             obstacles, safe, active, in.number("gain", 5.0, 0.0, in.gain_max()), in.name);
       }},
  };
  return table;
}

bool is_limit_type(const std::string& type) {
  for (const TaskType& t : task_types()) {
    if (type == t.type) return t.limit;
  }
  return false;
}

std::shared_ptr<tasks::Task> read_task(const Reader& r, const YAML::Node& node,
                                       const std::string& field, const std::string& name,
                                       const robot::RobotModel& model, double dt, bool& active,
                                       std::string& type) {
  type = r.text(r.require(node, "type", field, "a task type"), field + ".type");
  const TaskType* entry = nullptr;
  std::string types;
  for (const TaskType& t : task_types()) {
    if (type == t.type) entry = &t;
    types += types.empty() ? t.type : std::string(", ") + t.type;
  }
  if (entry == nullptr) r.fail(node["type"], field + ".type", "expected one of: " + types);
  std::vector<const char*> keys{"name", "type", "active"};
  keys.insert(keys.end(), entry->keys.begin(), entry->keys.end());
  r.check_keys(node, field, keys, "a " + type + " task");
  active = true;
  if (node["active"]) active = r.boolean(node["active"], field + ".active");
  return entry->make(TaskInput{r, node, field, name, model, dt});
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
               {"layout", "m", "dt", "fade_time", "gains", "supervisor", "gravity_estimate",
                "tasks", "levels"});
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
  if (root["supervisor"])
    detail::read_supervisor(r, root["supervisor"], "supervisor", settings.supervisor);
  if (root["gravity_estimate"]) {
    detail::read_gravity_estimate(r, root["gravity_estimate"], "gravity_estimate",
                                  settings.gravity_estimate);
  }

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

void detail::read_supervisor(const Reader& r, const YAML::Node& node, const std::string& field,
                             controller::SupervisorSettings& s) {
  r.check_keys(node, field,
               {"enabled", "threshold", "release", "dwell_on", "dwell_off", "offset_time",
                "rest_rate", "offset_limit", "expect_lag", "identify_time", "identify_tau",
                "identify_limit", "friction_torque", "release_power"});
  const auto at = [&](const char* key) { return field + "." + key; };
  if (node["enabled"]) s.enabled = r.boolean(node["enabled"], at("enabled"));
  if (node["expect_lag"]) s.expect_lag = r.boolean(node["expect_lag"], at("expect_lag"));
  for (const auto& [key, value] : {std::pair<const char*, double*>{"threshold", &s.threshold},
                                   {"release", &s.release},
                                   {"dwell_on", &s.dwell_on},
                                   {"dwell_off", &s.dwell_off},
                                   {"offset_time", &s.offset_time},
                                   {"rest_rate", &s.rest_rate},
                                   {"offset_limit", &s.offset_limit},
                                   {"identify_time", &s.identify_time},
                                   {"identify_tau", &s.identify_tau},
                                   {"identify_limit", &s.identify_limit},
                                   {"friction_torque", &s.friction_torque},
                                   {"release_power", &s.release_power}}) {
    if (node[key]) *value = r.number(node[key], at(key), 0.0);
  }
  if (!s.valid()) r.fail(node, field, "expected 0 <= release < threshold");
}

void detail::read_gravity_estimate(const Reader& r, const YAML::Node& node,
                                   const std::string& field,
                                   controller::GravityEstimatorSettings& v) {
  r.check_keys(node, field,
               {"enabled",           "observer_gain",   "identify_time",   "identify_forget",
                "identify_at_grasp", "learn_in_motion", "learn_distance",  "learn_acceleration",
                "learn_speed",       "noise",           "mass_fraction",   "payload_mass",
                "payload_reach",     "payload_offset",  "friction_torque", "limit_fraction",
                "freeze_level",      "freeze_time",     "learn_delay",     "transient_sigma"});
  const auto at = [&](const char* key) { return field + "." + key; };
  if (node["enabled"]) v.enabled = r.boolean(node["enabled"], at("enabled"));
  if (node["learn_in_motion"])
    v.learn_in_motion = r.boolean(node["learn_in_motion"], at("learn_in_motion"));
  if (node["identify_at_grasp"])
    v.identify_at_grasp = r.boolean(node["identify_at_grasp"], at("identify_at_grasp"));
  for (const auto& [key, value] :
       {std::pair<const char*, double*>{"observer_gain", &v.observer_gain},
        {"identify_time", &v.identify_time},
        {"identify_forget", &v.identify_forget},
        {"mass_fraction", &v.mass_fraction},
        {"payload_mass", &v.payload_mass},
        {"payload_reach", &v.payload_reach},
        {"payload_offset", &v.payload_offset},
        {"friction_torque", &v.friction_torque},
        {"limit_fraction", &v.limit_fraction},
        {"freeze_level", &v.freeze_level},
        {"freeze_time", &v.freeze_time},
        {"learn_speed", &v.learn_speed}}) {
    if (node[key]) *value = r.number(node[key], at(key), 0.0);
  }
  // The delay line holds learn_delay / dt observations (at most 1 s of them).
  if (node["learn_delay"])
    v.learn_delay = r.number(node["learn_delay"], at("learn_delay"), 0.0,
                             controller::GravityEstimatorSettings::kMaxLearnDelay);
  for (const auto& [key, value] :
       {std::pair<const char*, double*>{"learn_distance", &v.learn_distance},
        {"learn_acceleration", &v.learn_acceleration},
        {"transient_sigma", &v.transient_sigma},
        {"noise", &v.noise}}) {
    if (node[key]) *value = r.number_above(node[key], at(key), 0.0);
  }
}

void detail::read_controller_section(
    const Reader& r, const YAML::Node& node, ControllerSection& c,
    const std::function<void(const YAML::Node&, const std::string&)>& check_joints,
    const std::function<void(const YAML::Node&, const tasks::Vector6d&)>& check_speeds) {
  // First-order gains (1/s) at the scenarios' 1 kHz control rate (bounds::kGainTimesDtMax).
  constexpr double kGainMax = bounds::kGainTimesDtMax / 1e-3;
  r.check_keys(
      node, "controller",
      {"m", "K_qp", "K_qd", "clik_gain", "target", "posture_gain", "regularisation", "yield_gain",
       "yield", "fade_time", "box", "xdot_max", "xddot_max", "joint_limits_scale",
       "torque_limits_scale", "supervisor", "measurement_filter_time", "gravity_estimate"});
  if (node["m"]) {
    const double m = r.number(node["m"], "controller.m");
    if (m != 3.0 && m != 6.0) r.fail(node["m"], "controller.m", "must be 3 or 6");
    c.m = static_cast<int>(m);
  }
  if (node["K_qp"]) {
    c.K_qp = r.vector(node["K_qp"], "controller.K_qp", -1, 0.0, bounds::kJointStiffnessMax);
    check_joints(node["K_qp"], "controller.K_qp");
  }
  if (node["K_qd"]) {
    c.K_qd = r.vector(node["K_qd"], "controller.K_qd", -1, 0.0, bounds::kJointDampingMax);
    check_joints(node["K_qd"], "controller.K_qd");
  }
  if (node["clik_gain"])
    c.clik_gain = r.number(node["clik_gain"], "controller.clik_gain", 0.0, kGainMax);
  if (const YAML::Node t = node["target"]) {
    r.check_keys(t, "controller.target",
                 {"K_t", "max_linear_speed", "max_angular_speed", "smoothing_time",
                  "smoothing_stages", "max_lead", "lead_time"});
    if (t["K_t"]) c.target.K_t = r.number(t["K_t"], "controller.target.K_t", 0.0, kGainMax);
    if (t["max_linear_speed"]) {
      c.target.max_linear_speed =
          r.number(t["max_linear_speed"], "controller.target.max_linear_speed", 0.0);
    }
    if (t["max_angular_speed"]) {
      c.target.max_angular_speed =
          r.number(t["max_angular_speed"], "controller.target.max_angular_speed", 0.0);
    }
    if (t["smoothing_time"]) {
      c.target.smoothing_time =
          r.number(t["smoothing_time"], "controller.target.smoothing_time", 0.0);
    }
    if (t["max_lead"])
      c.target.max_lead = r.number(t["max_lead"], "controller.target.max_lead", 0.0);
    if (t["lead_time"])
      c.target.lead_time = r.number(t["lead_time"], "controller.target.lead_time", 0.0);
    if (t["smoothing_stages"]) {
      const double stages =
          r.number(t["smoothing_stages"], "controller.target.smoothing_stages", 1.0, 2.0);
      if (stages != 1.0 && stages != 2.0) {
        r.fail(t["smoothing_stages"], "controller.target.smoothing_stages", "must be 1 or 2");
      }
      c.target.smoothing_stages = static_cast<int>(stages);
    }
  }
  if (node["posture_gain"])
    c.posture_gain = r.number(node["posture_gain"], "controller.posture_gain", 0.0, kGainMax);
  if (node["regularisation"]) {
    c.regularisation = r.number(node["regularisation"], "controller.regularisation", 0.0);
  }
  if (node["yield_gain"])
    c.yield_gain = r.number(node["yield_gain"], "controller.yield_gain", 0.0, kGainMax);
  if (const YAML::Node y = node["yield"]) {
    r.check_keys(y, "controller.yield",
                 {"cartesian", "damping", "knee_force", "knee_speed", "angular_damping",
                  "knee_moment", "knee_angular_speed", "max_speed", "max_angular_speed",
                  "max_acceleration", "max_angular_acceleration", "filter_time"});
    tasks::YieldSettings& v = c.yield;
    if (y["cartesian"]) v.cartesian = r.boolean(y["cartesian"], "controller.yield.cartesian");
    for (const auto& [key, value, above] :
         {std::tuple{"damping", &v.damping, true},
          {"knee_force", &v.knee_force, false},
          {"knee_speed", &v.knee_speed, false},
          {"angular_damping", &v.angular_damping, true},
          {"knee_moment", &v.knee_moment, false},
          {"knee_angular_speed", &v.knee_angular_speed, false},
          {"max_speed", &v.max_speed, true},
          {"max_angular_speed", &v.max_angular_speed, true},
          {"max_acceleration", &v.max_acceleration, true},
          {"max_angular_acceleration", &v.max_angular_acceleration, true},
          {"filter_time", &v.filter_time, false}}) {
      if (!y[key]) continue;
      const std::string field = std::string("controller.yield.") + key;
      *value = above ? r.number_above(y[key], field, 0.0) : r.number(y[key], field, 0.0);
    }
  }
  if (node["fade_time"])
    c.fade_time = r.number(node["fade_time"], "controller.fade_time", 0.0, 10.0);
  if (const YAML::Node box = node["box"]) {
    r.check_keys(box, "controller.box", {"min", "max"});
    if (!box["min"] || !box["max"])
      r.fail(box, "controller.box", "needs 'min' and 'max' [x, y, z]");
    c.cartesian.p_min = r.vector(box["min"], "controller.box.min", 3);
    c.cartesian.p_max = r.vector(box["max"], "controller.box.max", 3);
    if ((c.cartesian.p_min.array() >= c.cartesian.p_max.array()).any()) {
      r.fail(box, "controller.box", "every min must be below its max");
    }
  }
  if (node["xdot_max"]) {
    c.cartesian.xdot_max = r.vector(node["xdot_max"], "controller.xdot_max", 6, 0.0);
    check_speeds(node["xdot_max"], c.cartesian.xdot_max);
  }
  if (node["xddot_max"]) {
    c.cartesian.xddot_max = r.vector(node["xddot_max"], "controller.xddot_max", 6, 0.0);
  }
  if (node["joint_limits_scale"]) {
    c.joint_limits_scale = r.number(node["joint_limits_scale"], "controller.joint_limits_scale",
                                    0.01, bounds::kScaleMax);
  }
  if (node["torque_limits_scale"]) {
    c.torque_limits_scale = r.number_above(
        node["torque_limits_scale"], "controller.torque_limits_scale", 0.0, bounds::kScaleMax);
  }
  if (node["measurement_filter_time"]) {
    c.measurement_filter_time =
        r.number(node["measurement_filter_time"], "controller.measurement_filter_time", 0.0, 1.0);
  }
  // The controller configuration's own supervisor reader (one set of keys and checks).
  if (const YAML::Node sup = node["supervisor"]) {
    detail::read_supervisor(r, sup, "controller.supervisor", c.supervisor);
  }
  if (const YAML::Node ge = node["gravity_estimate"]) {
    detail::read_gravity_estimate(r, ge, "controller.gravity_estimate", c.gravity_estimate);
  }
}

ControllerConfig controller_from_section(const ControllerSection& section,
                                         const robot::RobotModel& model) {
  controller::DefaultStackOptions options;
  options.m = section.m;
  options.fade_time = section.fade_time;
  options.K_p = tasks::Vector6d::Constant(section.clik_gain);
  options.target = section.target;
  options.posture_gain = section.posture_gain;
  options.yield_gain = section.yield_gain;
  options.rho = section.regularisation;
  options.joint_limits.scale = section.joint_limits_scale;
  options.cartesian_limits = section.cartesian;
  options.torque_limits = section.torque_limits_scale > 0.0;
  options.torque_scale = section.torque_limits_scale > 0.0 ? section.torque_limits_scale : 1.0;
  ControllerConfig config;
  config.stack =
      std::make_unique<controller::Stack>(controller::make_default_stack(model, options));
  config.settings.K_qp = section.K_qp;
  config.settings.K_qd = section.K_qd;
  config.settings.gravity_estimate = section.gravity_estimate;
  config.settings.supervisor = section.supervisor;
  config.settings.measurement_filter_time = section.measurement_filter_time;
  return config;
}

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
