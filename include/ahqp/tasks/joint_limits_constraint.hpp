// The joint limits of the hard level: position (16) with braking distance, velocity (17),
// acceleration (18) and jerk, on the controller's own references, as one bound row per joint.
#pragma once

#include <ahqp/tasks/task.hpp>

namespace ahqp::tasks {

/// The margin every joint limit row keeps below the limit (relative), covering the solver's bound
/// tolerance as the limit checker sees it (docs/notation.md, "The limits rows").
inline constexpr double kJointLimitsSolverMargin = 1e-6;

struct JointLimitsSettings {
  bool position = true;
  bool velocity = true;
  bool acceleration = true;
  bool jerk = true;
  /// The braking bound assumes this fraction of q̈_max (the rest is slack for the discrete time
  /// and the jerk limit, so the bounds of consecutive ticks stay compatible).
  double braking_fraction = 0.5;
  /// With the jerk bound on, the braking bound is the viability bound of velocity_interval.hpp:
  /// the stop ramps its deceleration at this fraction of q⃛_max (the rest is slack for the
  /// discrete time), so the bound is reachable with bounded jerk.
  double braking_jerk_fraction = 0.5;
  /// Every velocity, acceleration and jerk limit is multiplied by this (≤ 1 keeps a margin), and
  /// then always by 1 − kJointLimitsSolverMargin, whatever the scale: the solver meets a bound row
  /// to about 1e-10 in q̇, which the limit checker (1e-9 relative) would read as up to 1e-8 of the
  /// jerk limit (q⃛ is a second difference of q̇ over Δt = 1 ms).
  double scale = 1.0;
  /// Lowest-priority piece: q_d stays within this distance (rad) of the measured q (the window
  /// approached with a braking bound on the velocity relative to the measured q̇), so that the
  /// reference cannot run away from an arm that does not follow it (saturated torque, a wall: the
  /// torque K_qp (q_d − q) stays bounded). 0 turns it off. It reads the measured q and q̇, unlike
  /// the other pieces.
  double tracking_error_max = 0.2;
  /// Lowest-priority piece, with the impedance gains known (TickContext::K_qp, K_qd): the
  /// *measured* speed is kept within this fraction of q̇_max. The law (5) has no inertial
  /// feed-forward, so an arm lagging its reference by e closes that gap faster than q̇_d; the
  /// piece bounds K_qp (q_d − q) + K_qd q̇_d ≤ K_qd · fraction · q̇_max (and mirrored), i.e.
  /// q̇_d ≤ (K_qd V − K_qp (q_d(t−Δt) − q)) / (K_qd + K_qp Δt), approached jerk-aware. On that
  /// bound the spring's pull is replaced by damping towards V: the arm's speed approaches V from
  /// below instead of overshooting it (docs/notation.md, "The limits rows"). 0 turns it off;
  /// it is off (with the torque piece below) when `acceleration` is.
  double lag_speed_fraction = 0.98;
  /// With the gains known, after the lag piece: the torque (5) will command from this reference,
  /// K_qp (q_d − q) + K_qd (q̇_d − q̇) + g(q), within this fraction of ±τ_max (the reference
  /// does not ask for a torque the output stage would saturate). 0 turns it off.
  double impedance_torque_fraction = 0.95;
};

/// n bound rows lower_i ≤ q̇_i ≤ upper_i. Per joint, the interval is built in priority order
/// (velocity_interval.hpp): position+braking (q_d(t−Δt); with the jerk bound on, the jerk-limited
/// viability bound, reading q̇_d(t−Δt) and q̈_d(t−Δt) too), velocity, acceleration (χ(t−Δt)), jerk
/// (the previous reference acceleration); a lower-priority piece that would empty the interval is
/// violated as little as possible instead, so the hard level is always feasible on its own.
class JointLimitsConstraint final : public Task {
 public:
  explicit JointLimitsConstraint(const JointLimitsSettings& settings = {},
                                 std::string name = "joint_limits")
      : Task(std::move(name)), settings_(settings) {}

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

  JointLimitsSettings& settings() { return settings_; }
  const JointLimitsSettings& settings() const { return settings_; }

 private:
  JointLimitsSettings settings_;
};

}  // namespace ahqp::tasks
