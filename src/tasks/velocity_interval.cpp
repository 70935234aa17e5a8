#include <ahqp/tasks/velocity_interval.hpp>

#include <algorithm>
#include <cmath>

namespace ahqp::tasks {

double braking_velocity(double distance, double decel, double dt) {
  if (!(distance > 0.0)) return 0.0;
  const double a_dt = decel * dt;
  return -a_dt + std::sqrt(a_dt * a_dt + 2.0 * decel * distance);
}

VelocityInterval position_interval(double position, double min, double max, double decel,
                                   double dt) {
  VelocityInterval interval{
      std::max((min - position) / dt, -braking_velocity(position - min, decel, dt)),
      std::min((max - position) / dt, braking_velocity(max - position, decel, dt))};
  // A reference already beyond a limit (after an infeasible tick) may always head back at the
  // one-tick rate, however far the other limit is.
  if (position > max) interval.lo = std::min(interval.lo, interval.hi);
  if (position < min) interval.hi = std::max(interval.hi, interval.lo);
  return interval;
}

VelocityInterval velocity_interval(double v_max) {
  return {-v_max, v_max};
}

VelocityInterval jerk_aware_velocity_interval(double v_prev, double v_max, double j_max,
                                              double dt) {
  // Largest step u ≥ 0 with u + u² / (2 j Δt²) ≤ v_max − v_prev: after accelerating at u / Δt, the
  // jerk-limited return of the acceleration to 0 adds (u / Δt)² / (2 j) of velocity.
  auto largest_step = [&](double room) {
    if (room <= 0.0) return room;
    const double c = j_max * dt * dt;
    return -c + std::sqrt(c * c + 2.0 * c * room);
  };
  return {v_prev - largest_step(v_max + v_prev), v_prev + largest_step(v_max - v_prev)};
}

VelocityInterval acceleration_interval(double v_prev, double a_max, double dt) {
  return {v_prev - a_max * dt, v_prev + a_max * dt};
}

VelocityInterval jerk_interval(double v_prev, double a_prev, double j_max, double dt) {
  return {v_prev + (a_prev - j_max * dt) * dt, v_prev + (a_prev + j_max * dt) * dt};
}

VelocityInterval intersect_in_priority(const VelocityInterval& current,
                                       const VelocityInterval& next) {
  if (current.empty()) return current;
  const VelocityInterval both{std::max(current.lo, next.lo), std::min(current.hi, next.hi)};
  if (!both.empty()) return both;
  const double point = next.lo > current.hi ? current.hi : current.lo;
  return {point, point};
}

}  // namespace ahqp::tasks
