// One-dimensional velocity intervals for the bound rows of the hard level: the pieces of (16)-(18)
// plus the braking-distance (viability) bound, and their intersection in priority order so that
// the bound handed to the solver is never empty.
#pragma once

namespace ahqp::tasks {

/// lo ≤ v ≤ hi. Infinite ends mean "absent".
struct VelocityInterval {
  double lo = -1e300;
  double hi = 1e300;
  bool empty() const { return !(lo <= hi); }
};

/// Largest v ≥ 0 such that after moving at v for one tick the remaining distance still lets a
/// deceleration `decel` stop before the limit: v² ≤ 2 decel (distance − v Δt), i.e.
/// v = −decel Δt + √((decel Δt)² + 2 decel distance). A distance ≤ 0 gives 0.
double braking_velocity(double distance, double decel, double dt);

/// Position limits (16) one tick ahead with the braking bound, for a reference at `position`:
/// [max((min − p)/Δt, −braking(p − min)), min((max − p)/Δt, braking(max − p))]; for a reference
/// beyond a limit, the interval is widened to contain the one-tick return rate (never empty).
VelocityInterval position_interval(double position, double min, double max, double decel,
                                   double dt);

/// Distance travelled (≥ 0, toward +) by the jerk-limited stop from velocity v and acceleration a
/// (continuous time): the acceleration ramps at −jerk to −a_p (a_p ≤ max(decel, −a)), holds, and
/// ramps back to 0 as the velocity reaches 0. When even the fastest release of a negative a brings
/// the velocity to 0 first, the distance up to that zero. 0 when the motion never heads toward +.
double stopping_distance(double v, double a, double decel, double jerk);

/// (16) with a braking bound that is reachable with bounded jerk (the viability bound): the v of
/// this tick (acceleration (v − v_prev)/Δt) from which the jerk-limited stop of
/// `stopping_distance` (deceleration `decel`, jerk `jerk`) still ends inside [min, max], searched
/// within the one-tick jerk interval of jerk limit `jerk_max` (≥ `jerk`). When no v of that
/// interval is viable (a state that was not viable already), falls back to position_interval().
VelocityInterval viability_interval(double position, double min, double max, double v_prev,
                                    double a_prev, double decel, double jerk, double jerk_max,
                                    double dt);

/// The next velocity of the time-optimal jerk-limited stop from (v_prev, a_prev): the
/// acceleration moves by at most jerk Δt per tick, stays within ±a_max, and is released so that
/// velocity and acceleration reach 0 together (to the discrete rounding of the last tick).
double braking_step(double v_prev, double a_prev, double a_max, double jerk, double dt);

/// (17): [−v_max, v_max].
VelocityInterval velocity_interval(double v_max);

/// (17) with the jerk limit looked ahead: the step u = v − v_prev toward a velocity limit is at
/// most the u ≥ 0 with u + u²/(2 j_max Δt²) = v_max − v_prev (the velocity still gained while the
/// acceleration u/Δt returns to 0 at the jerk limit), and mirrored for −v_max.
VelocityInterval jerk_aware_velocity_interval(double v_prev, double v_max, double j_max, double dt);

/// (18): [v_prev − a_max Δt, v_prev + a_max Δt].
VelocityInterval acceleration_interval(double v_prev, double a_max, double dt);

/// Jerk bound on the change of (18): the acceleration (v − v_prev)/Δt stays within j_max Δt of
/// the previous acceleration a_prev: [v_prev + (a_prev − j_max Δt) Δt, v_prev + (a_prev + j_max Δt)
/// Δt].
VelocityInterval jerk_interval(double v_prev, double a_prev, double j_max, double dt);

/// Intersects `current` with `next` when the result is not empty; otherwise collapses `current`
/// to its point nearest `next` (the higher-priority interval wins, the lower one is violated
/// as little as possible). An empty `current` is returned unchanged.
VelocityInterval intersect_in_priority(const VelocityInterval& current,
                                       const VelocityInterval& next);

}  // namespace ahqp::tasks
