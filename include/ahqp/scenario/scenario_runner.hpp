// Runs a scenario: the plant and the controller (separate model instances) at the control rate,
// the person's force and the pushes applied at the tool point, scene events, the log.
#pragma once

#include <ahqp/analysis/limit_checker.hpp>
#include <ahqp/analysis/recovery.hpp>
#include <ahqp/analysis/run_log.hpp>
#include <ahqp/controller/compliance_supervisor.hpp>
#include <ahqp/robot/joint_limits.hpp>
#include <ahqp/scenario/scenario.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ahqp::controller {
class Controller;
}
namespace ahqp::sim {
class MujocoPlant;
}

namespace ahqp::scenario {

/// What RunOptions::on_tick sees of one tick: after the controller's tick, before the plant steps
/// with the tick's torque. The observer may add a force at the tool point or end the run.
struct TickView {
  double t = 0.0;  ///< s, the tick's time on the log's time base
  const controller::Controller* controller = nullptr;
  const sim::MujocoPlant* plant = nullptr;
  Eigen::Vector3d tool_position = Eigen::Vector3d::Zero();   ///< true tool point (m, W)
  Eigen::Vector3d tool_velocity = Eigen::Vector3d::Zero();   ///< m/s, W
  Eigen::Vector3d target = Eigen::Vector3d::Zero();          ///< the target of (12) (m, W)
  Eigen::Vector3d scripted_force = Eigen::Vector3d::Zero();  ///< person + pushes (N, W)
  std::optional<Eigen::Vector3d> hand;  ///< the person's hand while grasping (m, W)
  /// Set by the observer: a force (N, W) added at the tool point over the coming step.
  Eigen::Vector3d extra_force = Eigen::Vector3d::Zero();
  bool stop = false;  ///< set by the observer: the run ends after this tick
};

struct RunOptions {
  /// The baseline: the same scenario with the supervisor off (the robot keeps its stiffness).
  bool baseline = false;
  /// Replaces the scenario's seed (noise, mass perturbation, seeded placements).
  std::optional<std::uint64_t> seed;
  /// Writes each tick's measured solve time (wall clock, µs) into the log's solve_us column. Off
  /// by default, so that the same scenario and seed give a bit-identical log.csv (the column then
  /// reads 0); RunResult::max_solve_us is measured either way.
  bool log_solve_time = false;
  /// Called about every 1 % of the simulated time with the fraction done (0..1].
  std::function<void(double)> progress;
  /// When set, log.csv is streamed to this file row by row as the run goes (bounded memory for
  /// the longest runs), and RunResult::log keeps every log_stride-th row only (at most
  /// max_kept_rows rows) for the figures and plots. RunResult::limit_report covers every tick
  /// either way.
  std::filesystem::path log_file;
  /// The most rows RunResult::log keeps when the log is streamed (30000 rows are about 23 MB
  /// for 7 joints: 30 s at 1 kHz, the longest shipped scenario, are kept whole, a 3600 s run
  /// every 120th tick).
  long max_kept_rows = 30000;
  /// Called every tick (see TickView) on the running thread; it must not allocate when the run
  /// has to stay allocation-free (the live viewer's control thread).
  std::function<void(TickView&)> on_tick;
  /// Keep the per-tick records (log, tool positions, τ deviation, scenes, switches). Off, a run
  /// of any duration allocates nothing after its setup; RunResult then holds only the summary.
  bool record = true;
};

/// The plant's full position vector (qpos: arm, objects) at one instant, for a snapshot.
struct SceneState {
  std::string name;
  double t = 0.0;
  Eigen::VectorXd qpos;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< the target of (12) at that instant
  std::optional<Eigen::Vector3d> hand;               ///< the person's hand, when grasping
};

/// What the box-filling figures need, from the plant (true state).
struct BoxFillingRecord {
  /// Along the long axis (x in W): the far wall's inner face and each item's centre.
  double far_wall_x = 0.0;
  std::vector<double> items_x_start, items_x_end;
  std::vector<double> items_z_end;     ///< to tell an item that left the container
  std::vector<bool> items_inside_end;  ///< within the container's inner footprint at the end
  double peak_contact_force = 0.0;     ///< N, see docs/scenarios.md
};

struct RunResult {
  std::uint64_t seed = 1;
  bool baseline = false;
  analysis::RunLog log;
  robot::JointLimits limits;  ///< the controller model's limits (positions from the model)
  std::vector<controller::SwitchEvent> switches;
  /// Per tick, for the lift and reach-interrupted kinds (empty otherwise): ‖τ − g(q)‖∞ with g the
  /// plant's true gravity torque (its perturbed masses) at its true q (N·m): the torque beyond
  /// holding the arm up.
  std::vector<double> tau_dev;
  /// Per tick: the true (noise-free) position of the tool point in W, from the plant (m). The
  /// motion figures use it, so that measurement noise does not add to a path length.
  std::vector<Eigen::Vector3d> tool_position;
  std::vector<SceneState> scenes;  ///< requested snapshots, then grasp/release, switches, end
  BoxFillingRecord box;
  double wall_time_s = 0.0;
  double max_solve_us = 0.0;
  /// Empty when the run completed; otherwise what stopped it (plant fault) and when.
  std::string failure;
  /// The limit check of every tick, made as the run went (DESIGN.md's limits rule).
  std::optional<analysis::LimitCheckReport> limit_report;
  /// The recovery figures over every tick (analysis::RecoveryTracker, recovery_settings()), as
  /// the run went; empty: computed from `log` (every row kept).
  std::optional<analysis::RecoveryReport> recovery_report;
  long ticks_run = 0;  ///< control ticks simulated
  /// The control period of the run (s): the log's Δt (metrics.json dt_s; `ahqp check` expects it).
  double dt = 1e-3;
  long log_stride = 1;             ///< RunResult::log holds ticks 0, log_stride, 2 log_stride, ...
  std::filesystem::path log_file;  ///< where the full log was streamed (RunOptions::log_file)
  std::string log_error;           ///< empty, or why log_file is incomplete (e.g. a full disk)
  /// Ticks whose status latched or held the safe state (controller::is_fault), and the first.
  long safe_state_ticks = 0;
  double first_safe_state_t = -1.0;
  std::string first_safe_state_status;
  /// What the user should hear about, e.g. a target event that came in the free behaviour.
  std::vector<std::string> notes;
  /// Target events: when each was requested and when it was applied (-1: never, the run ended
  /// in the free behaviour).
  struct AppliedEvent {
    double t_requested = 0.0;
    double t_applied = -1.0;
  };
  std::vector<AppliedEvent> target_events;
  /// When the person's path was completed (sim::HumanHand::path_end_time; -1: never or no hand).
  double hand_path_end_t = -1.0;
};

/// The pose a target event asks for: its position, and its orientation or else `current`'s.
Eigen::Isometry3d target_pose(const TargetEvent& event, const Eigen::Isometry3d& current);

/// A log row's pose: position and unit quaternion (w, x, y, z), the quaternion's sign chosen on
/// the hemisphere of the previous row's (`previous`, updated), so that a pose near a half-turn
/// (w ≈ 0, e.g. a tool pointing down) does not flip sign from row to row. No allocation.
Eigen::Matrix<double, 7, 1> pose_row(const Eigen::Isometry3d& X, Eigen::Vector4d& previous);

/// The end of a run, simulated or through libfranka: the ticks run, the limit and recovery reports
/// of every tick, and the streamed log file closed (a failure to finish writing it goes to
/// RunResult::log_error, which makes the run's outputs incomplete).
void finish_run(RunResult& result, long ticks_run, analysis::LimitChecker& checker,
                const analysis::RecoveryTracker& recovery,
                std::optional<analysis::RunLogWriter>& writer);

/// Runs the scenario for its duration. Throws std::runtime_error (naming the file) when the model,
/// the scene or the settings cannot be set up; a plant fault during the run ends it early and is
/// reported in RunResult::failure.
RunResult run_scenario(const Scenario& scenario, const RunOptions& options = {});

}  // namespace ahqp::scenario
