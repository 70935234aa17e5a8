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
