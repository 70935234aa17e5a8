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

/// (17): [−v_max, v_max].
VelocityInterval velocity_interval(double v_max);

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
