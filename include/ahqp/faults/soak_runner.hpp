// The soak runner: randomised episodes (targets, pushes, grasps, one fault each) of the controller
// against the MuJoCo plant, every episode replayed through the limit checker (analysis), each
// fault's end state compared with documented_outcome(). Behind `ahqp soak`.
#pragma once

#include <ahqp/controller/controller.hpp>
#include <ahqp/faults/episode_fault.hpp>
#include <ahqp/faults/soak_stack.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace ahqp::faults {

struct SoakSettings {
  long ticks = 10000;  ///< total control ticks (the last episode may be shorter)
  std::uint64_t seed = 1;
  int episode_ticks = 2500;  ///< one episode: reset, target, pushes, grasp, fault (≥ 1500)
  /// Probability that an episode carries a fault (the kind is then uniform over the kinds).
  double fault_probability = 0.9;
  /// Fault kinds drawn from; empty: every kind of EpisodeFault except kNone.
  std::vector<EpisodeFault> kinds;
  std::filesystem::path model_file;  ///< the controller's robot model (e.g. models/panda/panda.xml)
  std::filesystem::path scene_file;  ///< the plant's scene (e.g. models/scenes/panda_table.xml)
  SoakStackSettings stack;
  controller::ControllerSettings controller;
  /// Every other episode runs on a perturbed plant: link masses drawn in ±mass_fraction, the Gaz
  /// friction model, measurement noise of noise_q rad / noise_dq rad/s.
  double mass_fraction = 0.2;
  double noise_q = 1e-5, noise_dq = 1e-4;
  /// Writes the log of episode `log_episode` (counted from 0) to `log_file` (log.csv's columns),
  /// to trace one episode; -1: none.
  long log_episode = -1;
  std::filesystem::path log_file;

  /// The first problem found, naming the field; empty when valid.
  std::string validate() const;
};

/// A fault that did not end in its documented state.
struct UnhandledFault {
  long episode = 0;
  EpisodeFault fault = EpisodeFault::kNone;
  std::string what;  ///< what differed, e.g. "safe state: expected false, got true (…)"
};

/// The longest run of ticks with a torque saturated that an episode may show (issue 11).
inline constexpr int kMaxSaturatedRunTicks = 50;

struct SoakReport {
  long ticks = 0;
  long episodes = 0;
  long faults_injected = 0;
  long faults_unhandled = 0;
  long limit_violations = 0;  ///< the limit checker's violations summed over the episodes
  double max_excess = 0.0;    ///< its largest relative excess
  long nan_torques = 0;       ///< ticks whose commanded τ had a NaN or Inf entry
  long safe_state_entries = 0;
  long unexpected_safe_states = 0;  ///< episodes latched without a fault that documents it
  long tau_saturated_ticks = 0;
  long rate_limited_ticks = 0;
  long solver_iteration_limits = 0;  ///< ticks whose solver hit its iteration cap
  long plant_faults = 0;             ///< episodes cut short by a MuJoCo warning in the plant
  double worst_tick_us = 0.0;        ///< the longest controller tick (wall clock)
  double median_tick_us = 0.0;
  std::array<long, kNumEpisodeFaults> injected_by_kind{};
  std::array<long, kNumEpisodeFaults> unhandled_by_kind{};
  /// Limit violations of the episodes of each kind (index 0: episodes without a fault).
  std::array<long, kNumEpisodeFaults> violations_by_kind{};
  /// Episodes of each kind in which the supervisor switched to the free behaviour at least once.
  std::array<long, kNumEpisodeFaults> switched_by_kind{};
  /// Largest supervisor deviation (rad, the e_q it judges) of each kind's episodes over the ticks
  /// spent in the constrained behaviour outside a safe state: its distance to the threshold is the
  /// margin against a switch nobody asked for.
  std::array<double, kNumEpisodeFaults> max_deviation_by_kind{};
  /// tau_saturated_ticks and rate_limited_ticks of each kind's episodes (they sum to the totals).
  std::array<long, kNumEpisodeFaults> tau_saturated_by_kind{};
  std::array<long, kNumEpisodeFaults> rate_limited_by_kind{};
  /// Limit violations by quantity (q_d, dq_d, ddq_d, dddq_d, tau, dtau, xdot_d_linear, …).
  std::map<std::string, long> violations_by_quantity;
  /// Violations on the tick a safe state latched or the one after (the latch's own step).
  long violations_at_safe_state_entry = 0;
  // Recovery from the disturbances (analysis::recovery_figures of each episode's log; maxima over
  // the episodes, counts summed).
  double max_measured_speed_ratio = 0.0;   ///< outside the disturbances and 0.3 s after them
  double peak_measured_speed_ratio = 0.0;  ///< over every tick
  int max_saturated_run_ticks = 0;         ///< outside the disturbances and 0.3 s after them
  int peak_saturated_run_ticks = 0;        ///< over every tick
  double max_time_to_rest_s = 0.0;
  long disturbances = 0;
  long disturbances_not_at_rest = 0;
  long braking_ticks = 0;
  long braking_entries = 0;  ///< the controller's braking mode began (ControllerData)
  long braking_exits = 0;    ///< and ended by itself
  long episodes_ending_braked = 0;
  /// Episodes with a speed ratio above 1, a saturated run beyond kMaxSaturatedRunTicks or a
  /// disturbance not followed by rest; the first 20 described.
  long episodes_not_recovered = 0;
  std::vector<std::string> not_recovered;
  std::array<double, kNumEpisodeFaults> max_speed_ratio_by_kind{};
  std::array<int, kNumEpisodeFaults> max_saturated_run_by_kind{};
  std::vector<UnhandledFault> unhandled;        ///< the first 100
  std::vector<std::string> violation_examples;  ///< the first 20 violations, one line each
  /// FNV-1a hash of every commanded τ and measured q, bit for bit: equal runs give equal digests.
  std::uint64_t digest = 0xcbf29ce484222325ULL;
};

/// Runs the soak. Throws std::invalid_argument for bad settings and the loaders' errors for bad
/// files; never throws from within an episode.
SoakReport run_soak(const SoakSettings& settings);

}  // namespace ahqp::faults
