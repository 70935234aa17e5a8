#include <ahqp/robot/joint_limits.hpp>
#include <ahqp/tasks/joint_limits_constraint.hpp>
#include <ahqp/tasks/velocity_interval.hpp>

#include <algorithm>

namespace ahqp::tasks {

RowCounts JointLimitsConstraint::row_counts(const VariableLayout& layout) const {
  return {0, 0, layout.n};
}

void JointLimitsConstraint::write(const TickContext& context, TaskRows& rows) const {
  const robot::JointLimits& limits = *context.limits;
  const double dt = context.dt;
  const double s = settings_.scale * (1.0 - kJointLimitsSolverMargin);
  for (int i = 0; i < context.layout.n; ++i) {
    VelocityInterval interval;
    const double decel = settings_.braking_fraction * s * limits.ddq_max(i);
    const double braking_jerk = settings_.braking_jerk_fraction * s * limits.dddq_max(i);
    if (settings_.position && settings_.jerk) {
      interval = viability_interval(context.q_d_prev(i), limits.q_min(i), limits.q_max(i),
                                    context.dq_d_prev(i), context.ddq_d_prev(i), decel,
                                    braking_jerk, s * limits.dddq_max(i), dt);
    } else if (settings_.position) {
      interval =
          position_interval(context.q_d_prev(i), limits.q_min(i), limits.q_max(i), decel, dt);
    }
    if (settings_.velocity) {
      VelocityInterval velocity = velocity_interval(s * limits.dq_max(i));
      if (settings_.jerk) {
        velocity = jerk_aware_velocity_interval(context.dq_d_prev(i), s * limits.dq_max(i),
                                                s * limits.dddq_max(i), dt);
      }
      interval = intersect_in_priority(interval, velocity);
    }
    if (settings_.acceleration) {
      interval = intersect_in_priority(
          interval, acceleration_interval(context.dq_d_prev(i), s * limits.ddq_max(i), dt));
    }
    if (settings_.jerk) {
      interval = intersect_in_priority(
          interval,
          jerk_interval(context.dq_d_prev(i), context.ddq_d_prev(i), s * limits.dddq_max(i), dt));
    }
    if (settings_.tracking_error_max > 0.0) {
      // In coordinates relative to the measured arm: q_d − q within ±e, approached with the
      // braking bound at q̈ of the relative motion (the arm's own acceleration is not known).
      const double e = settings_.tracking_error_max;
      VelocityInterval tracking =
          position_interval(context.q_d_prev(i) - context.q(i), -e, e, decel, dt);
      tracking.lo += context.dq(i);
      tracking.hi += context.dq(i);
      interval = intersect_in_priority(interval, tracking);
    }
    // (Only with the acceleration piece: approached without it, the bound would step q̇_d.)
    if (settings_.lag_speed_fraction > 0.0 && settings_.acceleration && context.K_qp != nullptr &&
        context.K_qd != nullptr && context.K_qp->size() == context.layout.n &&
        context.K_qd->size() == context.layout.n) {
      // The speed the impedance drives the arm to: on K_qp e(t) + K_qd q̇_d = K_qd V, with
      // e(t) = q_d(t−Δt) + q̇_d Δt − q, the spring and damper of (5) amount to K_qd (V − q̇), so
      // the measured q̇ approaches V without passing it. In coordinates shifted by b.
      const double kp = (*context.K_qp)(i), kd = (*context.K_qd)(i);
      if (kd > 0.0 && kp >= 0.0) {
        const double denominator = kd + kp * dt;
        const double v = kd * settings_.lag_speed_fraction * limits.dq_max(i) / denominator;
        // The Coriolis and centrifugal torque on joint i, −(m − g) at the measured q, q̇ (the other
        // joints' motion, which (5) does not compensate): the damping towards V must hold it too,
        // so it counts against the bound on the side it drives the joint to. (The inertial
        // coupling through H with the other references' accelerations is left out: fed back
        // through those accelerations it made the references oscillate.)
        double w = 0.0;
        if (context.m.size() == context.layout.n && context.g.size() == context.layout.n) {
          w = context.g(i) - context.m(i);
        }
        const double b = kp * (context.q_d_prev(i) - context.q(i)) / denominator;
        const double w_hi = std::max(0.0, w) / denominator, w_lo = std::min(0.0, w) / denominator;
        VelocityInterval lag =
            jerk_aware_velocity_interval(context.dq_d_prev(i) + b, v, s * limits.dddq_max(i), dt);
        lag.lo -= b + w_lo;
        lag.hi -= b + w_hi;
        interval = intersect_in_priority(interval, lag);
        if (settings_.impedance_torque_fraction > 0.0) {
          // The torque (5) will command, K_qp e(t) + K_qd (q̇_d − q̇) + g, within the fraction of
          // ±τ_max: no reference that the output stage would have to saturate.
          const double tau = settings_.impedance_torque_fraction * limits.tau_max(i);
          const double rest = kp * (context.q_d_prev(i) - context.q(i)) - kd * context.dq(i) +
                              (context.g.size() == context.layout.n ? context.g(i) : 0.0);
          const VelocityInterval torque{(-tau - rest) / denominator, (tau - rest) / denominator};
          interval = intersect_in_priority(interval, torque);
        }
      }
    }
    rows.bound_index(i) = i;
    rows.bound_coefficient(i) = 1.0;
    rows.bound_lower(i) = interval.lo;
    rows.bound_upper(i) = interval.hi;
  }
}

}  // namespace ahqp::tasks
