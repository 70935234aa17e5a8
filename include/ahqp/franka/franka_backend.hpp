// The real robot: a scenario's controller run through libfranka's torque callback
// (franka::Robot::control) against a Panda, or `ahqp franka-sim`, at `host`. What it sends, the
// limits it keeps and how every failure ends: docs/franka.md.
#pragma once
#include <ahqp/scenario/scenario.hpp>
#include <ahqp/scenario/scenario_runner.hpp>

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>

namespace ahqp::franka {

/// setCollisionBehavior's eight arrays (N·m for the 7 joints; N and N·m for the 6 Cartesian
/// components); the reflex fires above an upper threshold.
struct CollisionBehavior {
  std::array<double, 7> lower_torque_acceleration, upper_torque_acceleration;
  std::array<double, 7> lower_torque_nominal, upper_torque_nominal;
  std::array<double, 6> lower_force_acceleration, upper_force_acceleration;
  std::array<double, 6> lower_force_nominal, upper_force_nominal;
};

/// Thresholds for physical interaction (docs/franka.md): libfranka's example values (10-20 N·m,
/// 10-20 N) trip on the scenarios' pulls of up to 60 N, so the joint thresholds are the joints'
/// torque limits (87 N·m, 12 N·m at the wrist) and the force thresholds 100 N / 30 N·m; the lower
/// (contact) thresholds are half of them.
CollisionBehavior interaction_collision_behavior();

/// libfranka's default low-pass cutoff of Robot::control (franka::kDefaultCutoffFrequency, Hz).
inline constexpr double kDefaultTorqueCutoffHz = 100.0;

struct FrankaRunOptions {
  std::string host;  ///< the robot's (or franka-sim's) address
  /// RealtimeConfig::kEnforce when true (a PREEMPT_RT kernel and SCHED_FIFO are required), else
  /// kIgnore (tests, a development machine).
  bool enforce_realtime = false;
  /// After the run ends in a robot reflex (franka::ControlException), call
  /// automaticErrorRecovery() so that the robot is ready again (the run is not resumed).
  bool automatic_error_recovery = false;
  /// Low-pass cutoff (Hz) on the torque command against tau_J_d, as libfranka's control()
  /// applies it (a first-order filter, then the rate limit); in (0, 1000]. The default is
  /// libfranka's franka::kDefaultCutoffFrequency (100 Hz); franka::kMaxCutoffFrequency (1000)
  /// switches it off (the in-process controller has no filter).
  double cutoff_frequency = kDefaultTorqueCutoffHz;
  CollisionBehavior collision = interaction_collision_behavior();
  /// Where log.csv is streamed as the run goes (empty: no file). The callback hands each row to
  /// a ring of log_buffer_rows rows, which a writer thread drains into the file, the limit check
  /// and the recovery figures (every tick); RunResult::log keeps every log_stride-th row only
  /// (at most max_kept_rows), as the in-process run with RunOptions::log_file: bounded memory
  /// for any duration. Rows the ring had no room for (the writer fell behind by
  /// log_buffer_rows ms) are counted in RunResult::log_error, never waited for.
  std::filesystem::path log_file;
  long max_kept_rows = 30000;
  std::size_t log_buffer_rows = 8192;
};

/// Runs `scenario`'s controller on the robot at options.host for the scenario's duration and
/// returns what scenario::write_outputs() writes (log, switches, the tool's position from the
/// measured q through the controller's model). Setup errors (the scenario, the connection, a
/// rejected setting) throw std::runtime_error; anything that stops the run afterwards (the
/// controller's fault, the robot's reflex, a lost connection) ends it as documented and is
/// reported in RunResult::failure.
scenario::RunResult run_scenario_on_franka(const scenario::Scenario& scenario,
                                           const FrankaRunOptions& options);

}  // namespace ahqp::franka
