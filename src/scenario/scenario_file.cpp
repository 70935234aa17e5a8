#include <ahqp/io/controller_config.hpp>
#include <ahqp/robot/limits_file.hpp>
#include <ahqp/scenario/scenario_file.hpp>

#include "../io/supervisor_section.hpp"
#include "../yaml/yaml_reader.hpp"

#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace ahqp::scenario {
namespace {

// The shared YAML helper (the same wording as the controller configuration and the limits file)
// with the scenario's own pieces: 3-vectors and file paths relative to the scenario's folder.
class Reader : public yaml::Reader {
 public:
  explicit Reader(std::filesystem::path file)
      : yaml::Reader(file.string()), file_(std::move(file)) {}

  using yaml::Reader::fail;

  // A map whose keys must all be in `allowed`.
  void expect_map(const YAML::Node& node, const std::string& name,
                  std::initializer_list<const char*> allowed) const {
    check_keys(node, name, allowed);
  }

  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& name) const {
    return vector(node, name, 3);
  }

  std::filesystem::path path(const YAML::Node& node, const std::string& name) const {
    std::filesystem::path p = text(node, name);
    if (p.is_relative()) p = file_.parent_path() / p;
    p = p.lexically_normal();
    std::error_code error;  // a name too long for the file system is "no such file" too
    if (!std::filesystem::exists(p, error)) fail(node, name, "no such file " + p.string());
    return p;
  }

  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

constexpr double kInf = Reader::kInf;
// The largest seed a file may give (2^53: every seed is exact as a YAML number, too).
constexpr long long kMaxSeed = 9007199254740992LL;

// The robot's limits file (beside the model unless robot.limits names one); nullopt when it
// cannot be read (loading the model reports that).
std::optional<robot::LimitsFile> robot_limits(const Scenario& s) {
  try {
    return robot::read_limits_file(
        s.robot_limits.empty() ? s.robot_model.parent_path() / "limits.yaml" : s.robot_limits);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// A list of joint values has one entry per joint of the robot (its limits file's length).
void check_joint_count(const Reader& r, const YAML::Node& node, const std::string& field,
                       const Scenario& s) {
  const std::optional<robot::LimitsFile> limits = robot_limits(s);
  if (!limits) return;
  const auto n = static_cast<std::size_t>(limits->limits.dq_max.size());
  if (node.size() != n) {
    r.fail(node, field,
           "expected a list of " + std::to_string(n) + " numbers (one per joint of the robot, " +
               limits->file.string() + "), got " + std::to_string(node.size()) + " entries");
  }
}

// The commanded tool speed limits may not exceed the robot's (its limits file, when it has them).
void check_tool_speeds(const Reader& r, const YAML::Node& node, const Scenario& s,
                       const tasks::Vector6d& xdot_max) {
  const std::optional<robot::LimitsFile> found = robot_limits(s);
  if (!found) return;  // loading the model reports a bad or missing limits file
  const robot::LimitsFile& limits = *found;
  for (int i = 0; i < 6; ++i) {
    const double cap =
        i < 3 ? limits.limits.tool_linear_velocity_max : limits.limits.tool_angular_velocity_max;
    if (cap > 0.0 && xdot_max(i) > cap) {
      r.fail(node[i], "controller.xdot_max[" + std::to_string(i) + "]",
             "expected a number <= " + yaml::format_number(cap) + " (the robot's tool " +
                 (i < 3 ? "linear" : "angular") + " velocity limit in " + limits.file.string() +
                 "), got " + yaml::format_number(xdot_max(i)));
    }
  }
}

// Events timed after the run's end never happen: say so (a typo in a time, or a duration too
// short).
void check_event_times(const Reader& r, const YAML::Node& root, Scenario& s) {
  const auto late = [&](const YAML::Node& at, const std::string& field, double t) {
    if (t > s.duration) {
      s.warnings.push_back(r.where(at) + ": " + field + ": " + yaml::format_number(t) +
                           " s is after the end of the run (duration " +
                           yaml::format_number(s.duration) + " s); it never happens");
    }
  };
  for (std::size_t i = 0; i < s.target_events.size(); ++i) {
    late(root["target_events"][i]["t"], Reader::index("target_events", i) + ".t",
         s.target_events[i].t);
  }
  for (std::size_t i = 0; i < s.disturbances.size(); ++i) {
    late(root["disturbances"][i]["t"], Reader::index("disturbances", i) + ".t",
         s.disturbances[i].start_time);
  }
  for (std::size_t i = 0; i < s.grasps.size(); ++i) {
    late(root["grasps"][i]["t"], Reader::index("grasps", i) + ".t", s.grasps[i].t);
  }
  for (std::size_t i = 0; i < s.snapshots.size(); ++i) {
    late(root["outputs"]["snapshots"][i]["t"], Reader::index("outputs.snapshots", i) + ".t",
         s.snapshots[i].t);
  }
  if (s.human) {
    late(root["human"]["grasp_time"], "human.grasp_time", s.human->grasp_time);
    const YAML::Node points = root["human"]["waypoints"];
    for (std::size_t i = 0; i < s.human->waypoints.size(); ++i) {
      late(points[i]["t"], Reader::index("human.waypoints", i) + ".t", s.human->waypoints[i].t);
    }
  }
}

Eigen::Quaterniond read_quaternion(const Reader& r, const YAML::Node& node,
                                   const std::string& name) {
  const Eigen::VectorXd v = r.vector(node, name, 4);
  if (v.norm() < 1e-9) r.fail(node, name, "must be a non-zero quaternion [w, x, y, z]");
  return Eigen::Quaterniond(v(0), v(1), v(2), v(3)).normalized();
}

TargetEvent read_target(const Reader& r, const YAML::Node& node, const std::string& name,
                        bool timed) {
  if (timed) {
    r.expect_map(node, name, {"t", "position", "orientation"});
  } else {
    r.expect_map(node, name, {"position", "orientation"});
  }
  TargetEvent event;
  if (timed) {
    if (!node["t"]) r.fail(node, name, "needs 't'");
    event.t = r.number(node["t"], name + ".t", 0.0);
  }
  if (!node["position"]) r.fail(node, name, "needs 'position' [x, y, z]");
  event.position = r.vector3(node["position"], name + ".position");
  if (node["orientation"]) {
    event.orientation = read_quaternion(r, node["orientation"], name + ".orientation");
  }
  return event;
}

void read_robot(const Reader& r, const YAML::Node& node, Scenario& s) {
  r.expect_map(node, "robot", {"model", "limits", "initial_q"});
  if (!node["model"]) r.fail(node, "robot", "needs 'model' (the robot's MJCF file)");
  s.robot_model = r.path(node["model"], "robot.model");
  if (node["limits"]) s.robot_limits = r.path(node["limits"], "robot.limits");
  if (node["initial_q"]) {
    s.initial_q = r.vector(node["initial_q"], "robot.initial_q", -1);
    check_joint_count(r, node["initial_q"], "robot.initial_q", s);
  }
}

void read_plant(const Reader& r, const YAML::Node& node, Scenario& s) {
  r.expect_map(node, "plant",
               {"scene", "substeps", "integrator", "noise", "payload", "link_mass_scale",
                "link_mass_random_fraction", "gaz_friction", "gaz_friction_scale", "frictionloss"});
  sim::PlantSettings& p = s.plant;
  if (!node["scene"]) r.fail(node, "plant", "needs 'scene' (the plant's MJCF scene file)");
  p.scene_file = r.path(node["scene"], "plant.scene");
  if (node["substeps"])
    p.substeps = static_cast<int>(r.number(node["substeps"], "plant.substeps", 1, 100));
  if (node["integrator"]) {
    p.integrator = r.choice<sim::PlantIntegrator>(
        node["integrator"], "plant.integrator",
        {{"euler", sim::PlantIntegrator::kEuler}, {"implicit", sim::PlantIntegrator::kImplicit}});
  }
  if (const YAML::Node noise = node["noise"]) {
    r.expect_map(noise, "plant.noise", {"q_stddev", "dq_stddev"});
    if (noise["q_stddev"])
      p.noise.q_stddev = r.number(noise["q_stddev"], "plant.noise.q_stddev", 0.0);
    if (noise["dq_stddev"])
      p.noise.dq_stddev = r.number(noise["dq_stddev"], "plant.noise.dq_stddev", 0.0);
  }
  sim::PlantPerturbation& pert = p.perturbation;
  if (const YAML::Node payload = node["payload"]) {
    r.expect_map(payload, "plant.payload", {"mass", "com"});
    if (payload["mass"]) pert.payload.mass = r.number(payload["mass"], "plant.payload.mass", 0.0);
    if (payload["com"]) pert.payload.com = r.vector3(payload["com"], "plant.payload.com");
  }
  if (const YAML::Node scale = node["link_mass_scale"]) {
    const Eigen::VectorXd v = r.vector(scale, "plant.link_mass_scale", -1, 0.0);
    pert.link_mass_scale.assign(v.data(), v.data() + v.size());
  }
  if (node["link_mass_random_fraction"]) {
    pert.link_mass_random_fraction =
        r.number(node["link_mass_random_fraction"], "plant.link_mass_random_fraction", 0.0, 0.9);
  }
  if (node["gaz_friction"])
    pert.gaz_friction = r.boolean(node["gaz_friction"], "plant.gaz_friction");
  if (node["gaz_friction_scale"]) {
    pert.gaz_friction_scale = r.number(node["gaz_friction_scale"], "plant.gaz_friction_scale", 0.0);
  }
  if (const YAML::Node loss = node["frictionloss"]) {
    const Eigen::VectorXd v = r.vector(loss, "plant.frictionloss", -1, 0.0);
    pert.frictionloss.assign(v.data(), v.data() + v.size());
  }
}

void read_controller(const Reader& r, const YAML::Node& node, Scenario& s) {
  // The controller configuration reader's (io) reader of the compact section; the scenario adds
  // the checks against its robot's limits file.
  io::detail::read_controller_section(
      r, node, s.controller,
      [&](const YAML::Node& list, const std::string& field) {
        check_joint_count(r, list, field, s);
      },
      [&](const YAML::Node& list, const tasks::Vector6d& xdot_max) {
        check_tool_speeds(r, list, s, xdot_max);
      });
}

void read_human(const Reader& r, const YAML::Node& node, Scenario& s) {
  r.expect_map(node, "human",
               {"grasp_time", "release_time", "stiffness", "damping", "force_limit", "relative",
                "interpolation", "waypoints", "model", "max_lag", "max_push", "relax_time"});
  sim::HumanHandSettings h;
  if (!node["grasp_time"]) r.fail(node, "human", "needs 'grasp_time'");
  h.grasp_time = r.number(node["grasp_time"], "human.grasp_time", 0.0);
  if (node["release_time"])
    h.release_time = r.number(node["release_time"], "human.release_time", 0.0);
  if (node["stiffness"]) h.stiffness = r.number(node["stiffness"], "human.stiffness", 0.0);
  if (node["damping"]) h.damping = r.number(node["damping"], "human.damping", 0.0);
  if (node["force_limit"]) h.force_limit = r.number(node["force_limit"], "human.force_limit", 0.0);
  if (node["relative"]) h.relative_to_grasp = r.boolean(node["relative"], "human.relative");
  if (node["interpolation"]) {
    h.interpolation = r.choice<sim::HandInterpolation>(
        node["interpolation"], "human.interpolation",
        {{"smooth", sim::HandInterpolation::kSmooth}, {"linear", sim::HandInterpolation::kLinear}});
  }
  if (node["model"]) {
    h.model = r.choice<sim::HandModel>(
        node["model"], "human.model",
        {{"spring", sim::HandModel::kSpring}, {"easing", sim::HandModel::kEasing}});
  }
  if (node["max_lag"]) h.max_lag = r.number_above(node["max_lag"], "human.max_lag", 0.0);
  if (node["max_push"]) h.max_push = r.number_above(node["max_push"], "human.max_push", 0.0);
  if (node["max_push"] && node["max_lag"])
    r.fail(node["max_push"], "human.max_push", "give max_lag or max_push, not both");
  if (node["relax_time"])
    h.relax_time = r.number_above(node["relax_time"], "human.relax_time", 0.0);
  if (h.model != sim::HandModel::kEasing) {
    for (const char* key : {"max_lag", "max_push", "relax_time"}) {
      if (node[key]) {
        r.fail(node[key], std::string("human.") + key, "applies to 'model: easing' only");
      }
    }
  }
  const YAML::Node points = node["waypoints"];
  if (!points || !points.IsSequence() || points.size() == 0) {
    r.fail(points ? points : node, "human.waypoints", "must be a non-empty list of {t, p}");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string name = "human.waypoints[" + std::to_string(i) + "]";
    r.expect_map(points[i], name, {"t", "p"});
    if (!points[i]["t"] || !points[i]["p"]) r.fail(points[i], name, "needs 't' and 'p'");
    sim::HandWaypoint w;
    w.t = r.number(points[i]["t"], name + ".t", 0.0);
    w.p = r.vector3(points[i]["p"], name + ".p");
    if (!h.waypoints.empty() && !(w.t > h.waypoints.back().t)) {
      r.fail(points[i]["t"], name + ".t", "must be after the previous waypoint's");
    }
    h.waypoints.push_back(w);
  }
  if (!(h.release_time > h.grasp_time)) {
    r.fail(node, "human.release_time", "must be after 'human.grasp_time'");
  }
  const std::string problem = h.validate();
  if (!problem.empty()) r.fail(node, "human", problem);
  s.human = h;
}

void read_disturbances(const Reader& r, const YAML::Node& node, Scenario& s) {
  if (!node.IsSequence()) r.fail(node, "disturbances", "must be a list of pushes");
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string name = "disturbances[" + std::to_string(i) + "]";
    const YAML::Node d = node[i];
    r.expect_map(d, name, {"t", "duration", "direction", "magnitude", "profile"});
    if (!d["t"] || !d["duration"] || !d["direction"] || !d["magnitude"]) {
      r.fail(d, name, "needs 't', 'duration', 'direction' and 'magnitude'");
    }
    sim::ForceImpulse f;
    f.start_time = r.number(d["t"], name + ".t", 0.0);
    f.duration = r.number(d["duration"], name + ".duration", 1e-6);
    f.direction = r.vector3(d["direction"], name + ".direction");
    if (f.direction.norm() < 1e-9) r.fail(d["direction"], name + ".direction", "must be non-zero");
    // Capped (sim::kMaxPushMagnitude): a larger push is a collision, not an interaction.
    f.magnitude = r.number(d["magnitude"], name + ".magnitude", 0.0, sim::kMaxPushMagnitude);
    if (d["profile"]) {
      f.profile = r.choice<sim::ImpulseProfile>(d["profile"], name + ".profile",
                                                {{"half_sine", sim::ImpulseProfile::kHalfSine},
                                                 {"rectangle", sim::ImpulseProfile::kRectangle}});
    }
    s.disturbances.push_back(f);
  }
}

void read_grasps(const Reader& r, const YAML::Node& node, Scenario& s) {
  if (!node.IsSequence()) r.fail(node, "grasps", "must be a list of {t, object, action}");
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string name = "grasps[" + std::to_string(i) + "]";
    const YAML::Node g = node[i];
    r.expect_map(g, name, {"t", "object", "action", "payload"});
    if (!g["t"] || !g["object"] || !g["action"]) {
      r.fail(g, name, "needs 't', 'object' and 'action'");
    }
    GraspEvent e;
    e.t = r.number(g["t"], name + ".t", 0.0);
    e.object = r.text(g["object"], name + ".object");
    e.attach =
        r.choice<bool>(g["action"], name + ".action", {{"attach", true}, {"release", false}});
    if (g["payload"]) e.payload = r.boolean(g["payload"], name + ".payload");
    s.grasps.push_back(e);
  }
}

void read_box_filling(const Reader& r, const YAML::Node& node, Scenario& s) {
  r.expect_map(node, "box_filling",
               {"far_wall_geom", "items", "item1_x_range", "item_half_length"});
  BoxFillingSection& b = s.box_filling;
  if (node["far_wall_geom"])
    b.far_wall_geom = r.text(node["far_wall_geom"], "box_filling.far_wall_geom");
  if (const YAML::Node items = node["items"]) {
    if (!items.IsSequence()) r.fail(items, "box_filling.items", "must be a list of body names");
    for (std::size_t i = 0; i < items.size(); ++i) {
      b.items.push_back(r.text(items[i], "box_filling.items[" + std::to_string(i) + "]"));
    }
  }
  if (node["item1_x_range"]) {
    const Eigen::VectorXd v = r.vector(node["item1_x_range"], "box_filling.item1_x_range", 2);
    if (v(0) > v(1))
      r.fail(node["item1_x_range"], "box_filling.item1_x_range",
             "expected [min, max] with min <= max");
    b.item1_x_min = v(0);
    b.item1_x_max = v(1);
  }
  if (node["item_half_length"]) {
    b.item_half_length = r.number(node["item_half_length"], "box_filling.item_half_length", 0.0);
  }
}

void read_outputs(const Reader& r, const YAML::Node& node, Scenario& s) {
  r.expect_map(node, "outputs", {"plots", "snapshots"});
  if (node["plots"]) s.plots = r.boolean(node["plots"], "outputs.plots");
  if (const YAML::Node snaps = node["snapshots"]) {
    if (!snaps.IsSequence()) r.fail(snaps, "outputs.snapshots", "must be a list of {name, t}");
    for (std::size_t i = 0; i < snaps.size(); ++i) {
      const std::string name = "outputs.snapshots[" + std::to_string(i) + "]";
      r.expect_map(snaps[i], name, {"name", "t"});
      if (!snaps[i]["name"] || !snaps[i]["t"]) r.fail(snaps[i], name, "needs 'name' and 't'");
      SnapshotRequest q;
      q.name = r.text(snaps[i]["name"], name + ".name");
      q.t = r.number(snaps[i]["t"], name + ".t");
      s.snapshots.push_back(q);
    }
  }
}

}  // namespace

std::string_view to_string(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::kGeneric:
      return "generic";
    case ScenarioKind::kLift:
      return "lift";
    case ScenarioKind::kReachInterrupted:
      return "reach-interrupted";
    case ScenarioKind::kBoxFilling:
      return "box-filling";
    case ScenarioKind::kDisturbance:
      return "disturbance";
    case ScenarioKind::kReachBox:
      return "reach-box";
  }
  return "unknown";
}

namespace {

Scenario read_scenario(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file))
    throw ScenarioError(file.string() + ": no such scenario file");
  const Reader r(file);
  const YAML::Node root = r.load_file();
  if (!root.IsMap()) r.fail(root, "", "a scenario file must be a map of sections");
  r.expect_map(root, "the scenario",
               {"name", "kind", "description", "duration", "seed", "robot", "plant", "controller",
                "target", "target_events", "human", "disturbances", "tool_point", "grasps",
                "box_filling", "outputs", "controller_config"});
  Scenario s;
  s.file = file;
  if (!root["name"]) r.fail(root, "name", "missing (the scenario needs a name)");
  s.name = r.text(root["name"], "name");
  if (root["kind"]) {
    s.kind = r.choice<ScenarioKind>(root["kind"], "kind",
                                    {{"generic", ScenarioKind::kGeneric},
                                     {"lift", ScenarioKind::kLift},
                                     {"reach-interrupted", ScenarioKind::kReachInterrupted},
                                     {"box-filling", ScenarioKind::kBoxFilling},
                                     {"disturbance", ScenarioKind::kDisturbance},
                                     {"reach-box", ScenarioKind::kReachBox}});
  }
  if (root["description"]) s.description = r.text(root["description"], "description");
  if (!root["duration"]) r.fail(root, "duration", "missing (the simulated time, s)");
  s.duration = r.number(root["duration"], "duration", 1e-3, 3600.0);
  if (root["seed"])
    s.seed = static_cast<std::uint64_t>(r.integer(root["seed"], "seed", 0, kMaxSeed));
  if (!root["robot"]) r.fail(root, "robot", "missing (the robot section)");
  read_robot(r, root["robot"], s);
  if (!root["plant"]) r.fail(root, "plant", "missing (the plant section)");
  read_plant(r, root["plant"], s);
  if (root["controller"] && root["controller_config"]) {
    r.fail(root["controller_config"], "controller_config",
           "expected either controller or controller_config, not both");
  }
  if (root["controller"]) read_controller(r, root["controller"], s);
  if (root["controller_config"]) {
    s.controller_config = r.path(root["controller_config"], "controller_config");
  }
  if (root["target"]) s.initial_target = read_target(r, root["target"], "target", false);
  if (const YAML::Node events = root["target_events"]) {
    if (!events.IsSequence()) r.fail(events, "target_events", "must be a list of {t, position}");
    for (std::size_t i = 0; i < events.size(); ++i) {
      const std::string name = "target_events[" + std::to_string(i) + "]";
      const TargetEvent event = read_target(r, events[i], name, true);
      // Events apply in the order given: one listed after a later one would be skipped.
      if (!s.target_events.empty() && !(event.t > s.target_events.back().t)) {
        r.fail(events[i]["t"], name + ".t",
               "expected a time after the previous event's (" +
                   yaml::format_number(s.target_events.back().t) +
                   " s): target events are listed in time order, got " +
                   yaml::format_number(event.t));
      }
      s.target_events.push_back(event);
    }
  }
  if (root["human"]) read_human(r, root["human"], s);
  if (root["disturbances"]) read_disturbances(r, root["disturbances"], s);
  if (root["tool_point"]) s.tool_point = r.text(root["tool_point"], "tool_point");
  if (root["grasps"]) read_grasps(r, root["grasps"], s);
  if (root["box_filling"]) read_box_filling(r, root["box_filling"], s);
  if (root["outputs"]) read_outputs(r, root["outputs"], s);
  check_event_times(r, root, s);
  (void)kInf;
  return s;
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& file) {
  try {
    return read_scenario(file);
  } catch (const yaml::Error& e) {
    throw ScenarioError(e.what());
  } catch (const YAML::Exception& e) {
    throw ScenarioError(yaml::single_line(file.string() + ": cannot read (" + e.msg + ")"));
  }
}

}  // namespace ahqp::scenario
