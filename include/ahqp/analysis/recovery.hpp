// How a run recovers from its disturbances (docs/reliability.md, "Recovery figures"): measured
// joint speeds after each disturbance, saturated-torque runs and the time back to rest, from the
// log alone.
#pragma once

#include <ahqp/analysis/run_log.hpp>
#include <ahqp/robot/joint_limits.hpp>

#include <vector>

namespace ahqp::analysis {

/// A disturbance's time interval (s, the log's t): [start, end).
struct TimeWindow {
  double start = 0.0, end = 0.0;
};

struct RecoverySettings {
  /// A disturbance is a run of ticks whose logged external force |f_h| exceeds this (N), or a tick
  /// in one of `windows` (disturbances the log does not record, e.g. a scenario's pushes).
  double force_threshold = 1e-6;
  std::vector<TimeWindow> windows;
  /// The measured speeds must be back within their limits this long (s) after a disturbance ends.
  double recovery_time = 0.3;
  /// At rest: every |q̇_i − q̇_d,i|, low-passed over rest_filter_time (s) against measurement
  /// noise, at most rest_speed (rad/s): the arm moves only as its reference does (with the
  /// reference at rest, the arm is at rest).
  double rest_speed = 0.05;
  double rest_filter_time = 0.02;
  /// A disturbance after which the arm is not at rest is counted (disturbances_not_at_rest)
  /// only when this long (s) passed before the next one began or the run ended.
  double rest_deadline = 1.0;
  /// A commanded |τ_i| within this relative distance of τ_max,i counts as saturated.
  double saturation_tolerance = 1e-9;
};

struct RecoveryReport {
  int disturbances = 0;  ///< runs of disturbed ticks (|f_h| > force_threshold or in a window)
  /// max over ticks and joints of |q̇_i| / q̇_max,i (measured), over the whole run.
  double peak_measured_speed_ratio = 0.0;
  /// The same over the ticks outside [start, end + recovery_time] of every disturbance: above 1
  /// means a measured speed beyond its limit that no disturbance explains (or not recovered in
  /// time).
  double max_measured_speed_ratio = 0.0;
  /// Longest run of consecutive ticks with one joint's commanded torque at ±τ_max, over the ticks
  /// outside [start, end + recovery_time] of every disturbance (a run is cut there): the
  /// saturation that no disturbance explains. (Braking a joint that a push spun up can take
  /// longer than 50 ticks at τ_max; that is inside the recovery time, and the speed figure says
  /// whether the braking was done in time.)
  int max_saturated_run_ticks = 0;
  /// The same over every tick.
  int peak_saturated_run_ticks = 0;
  /// Largest time (s) from a disturbance's end to the first tick at rest (see RecoverySettings),
  /// over the disturbances that ended before the run did.
  double max_time_to_rest_s = 0.0;
  /// Disturbances after which the arm was not at rest within rest_deadline (those followed by the
  /// next one or by the run's end sooner are not judged).
  int disturbances_not_at_rest = 0;
  int braking_ticks = 0;  ///< ticks whose status is the braking mode ("braking")
};

/// The same figures row by row, as a run goes (a long run streams its log and keeps only every
/// n-th row: its figures come from every tick all the same). add() does not allocate.
class RecoveryTracker {
 public:
  /// The joints judged: the first min(num_joints, limits' size).
  RecoveryTracker(const robot::JointLimits& limits, int num_joints,
                  const RecoverySettings& settings = {});
  void add(const RunLogSample& sample);
  /// The report over every row added (the arm's rest after the last disturbance judged as far as
  /// the run went). Further add()s continue from where it was.
  RecoveryReport finish() const;

 private:
  /// Ends the rest search after a disturbance: rest found at `rest_t`, or not.
  void close_search(RecoveryReport& report, double rest_t, bool found) const;

  robot::JointLimits limits_;
  RecoverySettings settings_;
  Eigen::Index n_ = 0;
  long ticks_ = 0;
  double t_first_ = 0.0, t_prev_ = 0.0, alpha_ = 1.0;
  bool in_disturbance_ = false;
  bool disturbed_before_ = false;  // a disturbance ended earlier
  double last_disturbed_t_ = 0.0;  // t of the last disturbed tick
  bool searching_ = false;         // looking for rest after the last disturbance
  Eigen::VectorXd filtered_;
  std::vector<int> saturated_run_, unexcused_run_;
  RecoveryReport report_;
};

RecoveryReport recovery_figures(const RunLog& log, const robot::JointLimits& limits,
                                const RecoverySettings& settings = {});

}  // namespace ahqp::analysis
