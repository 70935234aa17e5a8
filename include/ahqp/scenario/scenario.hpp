// A simulated experiment as data: robot, plant, controller stack and gains, the person's script,
// disturbances, scene events, duration and outputs. Loaded from YAML (scenario_file.hpp), run by
// run_scenario() (scenario_runner.hpp). Schema: docs/scenarios.md.
#pragma once

#include <ahqp/controller/compliance_supervisor.hpp>
#include <ahqp/controller/gravity_estimator.hpp>
#include <ahqp/io/controller_section.hpp>
#include <ahqp/sim/force_impulse.hpp>
#include <ahqp/sim/human_hand.hpp>
#include <ahqp/sim/plant_settings.hpp>
#include <ahqp/tasks/cartesian_limits_constraint.hpp>
#include <ahqp/tasks/target_task.hpp>
#include <ahqp/tasks/yield_task.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ahqp::scenario {

/// Which experiment's figures metrics.json carries besides the common ones.
enum class ScenarioKind {
  kGeneric = 0,       ///< common figures only
  kLift,              ///< Experiment 1: the person lifts the tool
  kReachInterrupted,  ///< Experiment 2: the person stops a reach and guides the tool elsewhere
  kBoxFilling,        ///< Experiment 3: items pushed together in a container
  kDisturbance,       ///< short pushes rejected, a steady pull yields
  kReachBox,          ///< a target outside the Cartesian box
};

std::string_view to_string(ScenarioKind kind);

/// The controller's stack and gains in a scenario's compact form (io::ControllerSection: read and
/// built by the controller configuration reader).
using ControllerSection = io::ControllerSection;

/// A change of the target pose of (12) at time t (the orientation is kept when not given).
struct TargetEvent {
  double t = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::optional<Eigen::Quaterniond> orientation;
};

/// A scene event: attach (weld) or release an object at the hand at time t. The controller's
/// payload follows the attached object's mass when `payload` is true.
struct GraspEvent {
  double t = 0.0;
  std::string object;  ///< body name; the scene has a weld hand–object
  bool attach = true;
  bool payload = true;
};

/// A rendered PNG at a named time (`t` < 0: the end of the run).
struct SnapshotRequest {
  std::string name;
  double t = 0.0;
};

/// Figures of the box-filling scenario: the container's long axis and the items in order.
struct BoxFillingSection {
  std::string far_wall_geom = "far_wall";  ///< geom whose inner face ends the long axis
  std::vector<std::string> items;          ///< item bodies from the far wall inwards
  /// Item 1's start x is drawn uniformly in this range (m, W) with the run's seed.
  double item1_x_min = 0.0, item1_x_max = 0.0;
  double item_half_length = 0.03;  ///< m, half the item's size along the long axis
};

struct Scenario {
  std::filesystem::path file;  ///< where it was loaded from (for messages)
  /// What the reader accepted but a user should hear about ("FILE:LINE:COL: field: ..."), e.g. an
  /// event timed after the end of the run. `ahqp run` prints them.
  std::vector<std::string> warnings;
  std::string name;
  ScenarioKind kind = ScenarioKind::kGeneric;
  std::string description;
  double duration = 5.0;  ///< s simulated
  std::uint64_t seed = 1;

  std::filesystem::path robot_model;         ///< controller's robot model (MJCF)
  std::filesystem::path robot_limits;        ///< empty: limits.yaml beside the model
  std::optional<Eigen::VectorXd> initial_q;  ///< empty: the model's home

  sim::PlantSettings plant;  ///< the scene, noise and perturbation (noise seed = the run's)
  ControllerSection controller;
  /// A controller configuration file (docs/configuration.md) used instead of `controller`.
  std::filesystem::path controller_config;

  /// The target at t = 0 (empty: the initial tool pose) and its later changes.
  std::optional<TargetEvent> initial_target;
  std::vector<TargetEvent> target_events;

  std::optional<sim::HumanHandSettings> human;  ///< the person's hand at the tool point
  std::vector<sim::ForceImpulse> disturbances;  ///< pushes at the tool point
  std::string tool_point = "tcp";               ///< site where forces act
  std::vector<GraspEvent> grasps;
  BoxFillingSection box_filling;

  std::vector<SnapshotRequest> snapshots;
  bool plots = true;
};

}  // namespace ahqp::scenario
