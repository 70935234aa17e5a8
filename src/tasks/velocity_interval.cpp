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

double stopping_distance(double v, double a, double decel, double jerk) {
  // Never heads toward +: at rest or moving away, and any positive a is released before the
  // velocity turns positive.
  if (v <= 0.0 && (a <= 0.0 || v + a * a / (2.0 * jerk) <= 0.0)) return 0.0;
  if (a <= 0.0 && v <= a * a / (2.0 * jerk)) {
    // Even the fastest release of a overshoots: the distance until v + a t + j t²/2 = 0.
    const double t = (-a - std::sqrt(std::max(0.0, a * a - 2.0 * jerk * v))) / jerk;
    return std::max(0.0, v * t + a * t * t / 2.0 + jerk * t * t * t / 6.0);
  }
  // Ramp a down to −a_p at the jerk limit (t1), hold it (t2), ramp back to 0 (t3) as v reaches 0.
  // Without the hold, v + (a² − 2 a_p²)/(2 j) = 0 gives a_p; an a already below −decel is held.
  double a_p = std::sqrt(jerk * v + 0.5 * a * a);
  double t2 = 0.0;
  const double cap = std::max(decel, -a);
  if (a_p > cap) {
    a_p = cap;
    t2 = std::max(0.0, (v + (a * a - 2.0 * a_p * a_p) / (2.0 * jerk)) / a_p);
  }
  const double t1 = std::max(0.0, (a + a_p) / jerk);
  const double t3 = a_p / jerk;
  double x = v * t1 + a * t1 * t1 / 2.0 - jerk * t1 * t1 * t1 / 6.0;
  const double v1 = v + a * t1 - jerk * t1 * t1 / 2.0;
  x += v1 * t2 - a_p * t2 * t2 / 2.0;
  const double v2 = v1 - a_p * t2;
  x += v2 * t3 - a_p * t3 * t3 / 2.0 + jerk * t3 * t3 * t3 / 6.0;
  return std::max(0.0, x);
}

VelocityInterval viability_interval(double position, double min, double max, double v_prev,
                                    double a_prev, double decel, double jerk, double jerk_max,
                                    double dt) {
  // Viable toward max: the stop that starts after this tick ends at or before max (and mirrored).
  // Both tests are monotone in v (a faster, more accelerated reference needs more room).
  auto upper_viable = [&](double v) {
    return stopping_distance(v, (v - v_prev) / dt, decel, jerk) <= max - (position + v * dt);
  };
  auto lower_viable = [&](double v) {
    return stopping_distance(-v, -(v - v_prev) / dt, decel, jerk) <= (position + v * dt) - min;
  };
  const VelocityInterval reach = jerk_interval(v_prev, a_prev, jerk_max, dt);
  // Largest (smallest) viable v of the reachable interval, by bisection to far below the
  // solver's tolerances: 60 halvings of an interval 2 j Δt² wide.
  auto boundary = [&](auto&& viable, double good, double bad) {
    for (int k = 0; k < 60 && good != bad; ++k) {
      const double mid = 0.5 * (good + bad);
      if (mid == good || mid == bad) break;
      (viable(mid) ? good : bad) = mid;
    }
    return good;
  };
  VelocityInterval interval{(min - position) / dt, (max - position) / dt};
  if (!upper_viable(reach.hi)) {
    if (!upper_viable(reach.lo)) return position_interval(position, min, max, decel, dt);
    interval.hi = boundary(upper_viable, reach.lo, reach.hi);
  }
  if (!lower_viable(reach.lo)) {
    if (!lower_viable(reach.hi)) return position_interval(position, min, max, decel, dt);
    interval.lo = boundary(lower_viable, reach.hi, reach.lo);
  }
  if (interval.empty()) return position_interval(position, min, max, decel, dt);
  return interval;
}

double braking_step(double v_prev, double a_prev, double a_max, double jerk, double dt) {
  // The acceleration a of this tick after which releasing a to 0 in steps of j Δt ends at v = 0:
  // v + a Δt + (release) = 0 gives |a|² + j Δt |a| − 2 j |v| = 0 once |v| > j Δt², and a = −v/Δt
  // (one tick) below that.
  if (!(a_max > 0.0) || !(jerk > 0.0)) return 0.0;  // no limits to brake within: stop
  const double speed = std::abs(v_prev);
  const double j_dt = jerk * dt;
  double a_stop = -v_prev / dt;
  if (speed > j_dt * dt) {
    const double magnitude = 0.5 * (-j_dt + std::sqrt(j_dt * j_dt + 8.0 * jerk * speed));
    a_stop = v_prev > 0.0 ? -magnitude : magnitude;
  }
  // The jerk step, then the acceleration limit (which wins should the two disagree).
  const double a =
      std::min(std::max(a_stop, std::max(a_prev - j_dt, -a_max)), std::min(a_prev + j_dt, a_max));
  if (a == a_stop && speed <= j_dt * dt) return 0.0;
  return v_prev + a * dt;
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
