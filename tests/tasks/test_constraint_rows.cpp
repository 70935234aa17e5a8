// The hard-level rows against (14)-(19) written out here, and closed loops that drive single
// joints into their limits through the bounds alone.
#include "task_test_support.hpp"

#include <ahqp/tasks/cartesian_half_space_constraint.hpp>
#include <ahqp/tasks/cartesian_limits_constraint.hpp>
#include <ahqp/tasks/joint_limits_constraint.hpp>
#include <ahqp/tasks/torque_limits_constraint.hpp>
#include <ahqp/tasks/velocity_interval.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace ahqp::tasks {
namespace {

using testing::random_context;
using testing::random_vector;
using testing::RowBuffers;

TEST(VelocityInterval, BrakingVelocityStopsExactlyAtTheLimit) {
  // v² = 2 a (d − v Δt): after one tick at v, braking at a covers v²/(2a) = the distance left.
  std::mt19937 rng(30);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const double d = unit(rng), a = 1 + 20 * unit(rng), dt = 1e-3;
    const double v = braking_velocity(d, a, dt);
    EXPECT_NEAR(v * v, 2 * a * (d - v * dt), 1e-12);
  }
  EXPECT_EQ(braking_velocity(-0.1, 10, 1e-3), 0.0);
}

TEST(VelocityInterval, PositionIntervalBeyondALimitHeadsBack) {
  // 0.01 rad beyond the upper limit: the interval holds the return at (max − p)/Δt.
  const VelocityInterval above = position_interval(1.01, -2.0, 1.0, 5.0, 1e-3);
  EXPECT_LE(above.lo, above.hi);
  EXPECT_NEAR(above.hi, -10.0, 1e-12);
  const VelocityInterval below = position_interval(-2.01, -2.0, 1.0, 5.0, 1e-3);
  EXPECT_LE(below.lo, below.hi);
  EXPECT_NEAR(below.lo, 10.0, 1e-12);
}

TEST(VelocityInterval, JerkAwareVelocityBoundLeavesRoomToStopAccelerating) {
  // Step to the bound, then bring the acceleration back to 0 at the jerk limit tick by tick: the
  // velocity never passes v_max.
  std::mt19937 rng(34);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double v_max = 2.175, j_max = 7500.0, dt = 1e-3;
  for (int k = 0; k < 200; ++k) {
    const double v_prev = (2 * unit(rng) - 1) * v_max;
    const VelocityInterval interval = jerk_aware_velocity_interval(v_prev, v_max, j_max, dt);
    EXPECT_LE(interval.lo, v_prev);
    EXPECT_GE(interval.hi, v_prev);
    double v = interval.hi;
    double a = (interval.hi - v_prev) / dt;
    while (a > 0.0) {
      a = std::max(0.0, a - j_max * dt);
      v += a * dt;
    }
    EXPECT_LE(v, v_max + 1e-12);
  }
}

TEST(VelocityInterval, IntersectionInPriorityNeverEmpties) {
  const VelocityInterval a{0.0, 1.0};
  const VelocityInterval inside = intersect_in_priority(a, {0.5, 2.0});
  EXPECT_EQ(inside.lo, 0.5);
  EXPECT_EQ(inside.hi, 1.0);
  const VelocityInterval above = intersect_in_priority(a, {2.0, 3.0});
  EXPECT_EQ(above.lo, 1.0);
  EXPECT_EQ(above.hi, 1.0);
  const VelocityInterval below = intersect_in_priority(a, {-3.0, -2.0});
  EXPECT_EQ(below.lo, 0.0);
  EXPECT_EQ(below.hi, 0.0);
}

TEST(JointLimitsConstraint, WithoutJerkBoundsAreTheIntersectionOfFourteenToEighteen) {
  // With the jerk bound on, the braking bound is the viability bound (test_viability.cpp).
  std::mt19937 rng(31);
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  JointLimitsSettings settings;
  settings.jerk = false;
  settings.scale = 1.0;  // the published limits, less the solver's margin (always kept)
  const double keep = 1.0 - kJointLimitsSolverMargin;
  settings.tracking_error_max = 0.0;  // the robot's limits only (the tracking window: below)
  const JointLimitsConstraint constraint(settings);
  for (int k = 0; k < 200; ++k) {
    TickContext context = random_context(rng, layout, limits);
    RowBuffers rows(constraint, layout);
    rows.write(constraint, context);
    for (int i = 0; i < 7; ++i) {
      EXPECT_EQ(rows.index(i), i);
      EXPECT_EQ(rows.coefficient(i), 1.0);
      const double dt = context.dt, q = context.q_d_prev(i), v = context.dq_d_prev(i);
      const double a_b = 0.5 * keep * limits.ddq_max(i);
      // (16) one tick ahead, with the braking bound v² ≤ 2 a_b (q_max − q − v Δt).
      double hi = (limits.q_max(i) - q) / dt;
      double lo = (limits.q_min(i) - q) / dt;
      const double up = limits.q_max(i) - q, down = q - limits.q_min(i);
      hi = std::min(hi, -a_b * dt + std::sqrt(a_b * a_b * dt * dt + 2 * a_b * up));
      lo = std::max(lo, a_b * dt - std::sqrt(a_b * a_b * dt * dt + 2 * a_b * down));
      // (17), (18).
      const double dq_max = keep * limits.dq_max(i), ddq_max = keep * limits.ddq_max(i);
      const double pieces[2][2] = {{-dq_max, dq_max}, {v - ddq_max * dt, v + ddq_max * dt}};
      bool all_compatible = true;
      for (const auto& piece : pieces) {
        lo = std::max(lo, piece[0]);
        hi = std::min(hi, piece[1]);
        all_compatible = all_compatible && lo <= hi;
      }
      EXPECT_LE(rows.bound_lower(i), rows.bound_upper(i));
      if (all_compatible) {
        EXPECT_NEAR(rows.bound_lower(i), lo, 1e-9);
        EXPECT_NEAR(rows.bound_upper(i), hi, 1e-9);
      }
    }
  }
}

// The robot's limits alone: no measured arm in these loops, so no tracking window.
JointLimitsSettings limits_only() {
  JointLimitsSettings settings;
  settings.tracking_error_max = 0.0;
  return settings;
}

// Drives one joint toward `desired` velocities (a bang-bang square wave far beyond every limit)
// with q̇ clamped into the written bound each tick, and reports the largest relative excess of
// position, velocity, acceleration and (when the settings bound it) jerk over their limits (0 when
// none is exceeded).
double drive_joint_into_limits(const JointLimitsSettings& settings, int joint, double amplitude,
                               double period_s, double* highest = nullptr) {
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context(layout);
  context.limits = &limits;
  context.q_d_prev = 0.5 * (limits.q_min + limits.q_max);
  const JointLimitsConstraint constraint(settings);
  RowBuffers rows(constraint, layout);
  double excess = 0.0;
  const int ticks = 10000;  // 10 s at 1 kHz
  for (int k = 0; k < ticks; ++k) {
    const double t = k * context.dt;
    const double desired = std::fmod(t, period_s) < 0.5 * period_s ? amplitude : -amplitude;
    rows.write(constraint, context);
    const double dq = std::clamp(desired, rows.bound_lower(joint), rows.bound_upper(joint));
    const double ddq = (dq - context.dq_d_prev(joint)) / context.dt;
    const double q = context.q_d_prev(joint) + dq * context.dt;
    excess = std::max({excess, (q - limits.q_max(joint)) / std::abs(limits.q_max(joint)),
                       (limits.q_min(joint) - q) / std::abs(limits.q_min(joint)),
                       std::abs(dq) / limits.dq_max(joint) - 1.0,
                       std::abs(ddq) / limits.ddq_max(joint) - 1.0});
    if (settings.jerk) {
      const double dddq = (ddq - context.ddq_d_prev(joint)) / context.dt;
      excess = std::max(excess, std::abs(dddq) / limits.dddq_max(joint) - 1.0);
    }
    context.ddq_d_prev(joint) = ddq;
    context.dq_d_prev(joint) = dq;
    context.q_d_prev(joint) = q;
    if (highest != nullptr) *highest = std::max(*highest, q);
  }
  return std::max(excess, 0.0);
}

TEST(JointLimitsConstraint, TenSecondsIntoEveryJointsLimitsNeverExceedsOne) {
  for (int joint = 0; joint < 7; ++joint) {
    for (double period : {1.0, 4.0, 9.0}) {
      double highest = -1e9;
      EXPECT_LE(drive_joint_into_limits(limits_only(), joint, 50.0, period, &highest), 1e-9)
          << "joint " << joint << " period " << period;
      // The drive is not vacuous: with the long periods the joint comes to rest at its limit.
      if (period > 5.0) {
        EXPECT_GT(highest, testing::panda_limits().q_max(joint) - 1e-3) << "joint " << joint;
      }
    }
  }
}

TEST(JointLimitsConstraint, WithoutAccelerationAndJerkPositionAndVelocityStillHold) {
  JointLimitsSettings settings = limits_only();
  settings.acceleration = false;
  settings.jerk = false;
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context(layout);
  context.limits = &limits;
  context.q_d_prev = 0.5 * (limits.q_min + limits.q_max);
  const JointLimitsConstraint constraint(settings);
  RowBuffers rows(constraint, layout);
  for (int k = 0; k < 5000; ++k) {
    rows.write(constraint, context);
    for (int i = 0; i < 7; ++i) {
      const double dq = std::clamp(100.0, rows.bound_lower(i), rows.bound_upper(i));
      context.q_d_prev(i) += dq * context.dt;
      EXPECT_LE(context.q_d_prev(i), limits.q_max(i) + 1e-12);
      EXPECT_LE(dq, limits.dq_max(i));
    }
  }
}

TEST(JointLimitsConstraint, ReferenceStaysWithinTheTrackingWindowOfABlockedArm) {
  // The measured arm is blocked in mid-range; the reference is driven away at 50 rad/s demands,
  // back and forth: q_d − q stays within the window (0.2 rad, plus what the jerk-limited turn
  // takes: less than 2 ticks at full speed), and no limit of the robot is exceeded.
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context(layout);
  context.limits = &limits;
  context.q = 0.5 * (limits.q_min + limits.q_max);
  context.q_d_prev = context.q;
  const JointLimitsConstraint constraint;  // the defaults: window 0.2 rad
  RowBuffers rows(constraint, layout);
  double widest = 0.0;
  for (int k = 0; k < 4000; ++k) {
    rows.write(constraint, context);
    const double desired = (k / 1000) % 2 == 0 ? 50.0 : -50.0;
    for (int i = 0; i < 7; ++i) {
      const double dq = std::clamp(desired, rows.bound_lower(i), rows.bound_upper(i));
      const double ddq = (dq - context.dq_d_prev(i)) / context.dt;
      EXPECT_LE(std::abs(ddq), limits.ddq_max(i));
      EXPECT_LE(std::abs(ddq - context.ddq_d_prev(i)) / context.dt, limits.dddq_max(i) * 1.000001);
      context.ddq_d_prev(i) = ddq;
      context.dq_d_prev(i) = dq;
      context.q_d_prev(i) += dq * context.dt;
      widest = std::max(widest, std::abs(context.q_d_prev(i) - context.q(i)));
    }
  }
  EXPECT_GT(widest, 0.199);  // the window is reached
  EXPECT_LT(widest, 0.2 + 2 * 2.61e-3);
}

// A 1-DoF arm per joint (inertia I_i, no gravity, no friction) under the joint impedance law (5)
// without feed-forward, τ = K_qp (q_d − q) + K_qd (q̇_d − q̇), clamped at ±τ_max; the reference is
// driven at ±50 rad/s demands through the bound rows alone. Returns the largest measured
// |q̇_i| / q̇_max,i and the largest unclamped |τ_i| / τ_max,i.
std::pair<double, double> drive_impedance_arm(const JointLimitsSettings& settings) {
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context(layout);
  context.limits = &limits;
  Eigen::VectorXd K_qp(7), K_qd(7), inertia(7);
  K_qp << 600, 600, 600, 600, 250, 150, 50;
  K_qd << 50, 50, 50, 50, 30, 25, 15;
  inertia << 1.0, 2.0, 1.0, 0.5, 1.0, 0.3, 0.1;  // joint 5: 15 rad/s² needs 15 > 12 N·m
  context.K_qp = &K_qp;
  context.K_qd = &K_qd;
  context.q = 0.5 * (limits.q_min + limits.q_max);
  context.q_d_prev = context.q;
  const JointLimitsConstraint constraint(settings);
  RowBuffers rows(constraint, layout);
  double speed = 0.0, torque = 0.0;
  for (int k = 0; k < 3000; ++k) {
    rows.write(constraint, context);
    const double desired = (k / 1000) % 2 == 0 ? 50.0 : -50.0;
    for (int i = 0; i < 7; ++i) {
      const double dq_d = std::clamp(desired, rows.bound_lower(i), rows.bound_upper(i));
      const double ddq_d = (dq_d - context.dq_d_prev(i)) / context.dt;
      EXPECT_LE(std::abs(ddq_d), limits.ddq_max(i));
      context.ddq_d_prev(i) = ddq_d;
      context.dq_d_prev(i) = dq_d;
      context.q_d_prev(i) += dq_d * context.dt;
      const double tau =
          K_qp(i) * (context.q_d_prev(i) - context.q(i)) + K_qd(i) * (dq_d - context.dq(i));
      torque = std::max(torque, std::abs(tau) / limits.tau_max(i));
      const double applied = std::clamp(tau, -limits.tau_max(i), limits.tau_max(i));
      context.dq(i) += applied / inertia(i) * context.dt;  // semi-implicit Euler
      context.q(i) += context.dq(i) * context.dt;
      speed = std::max(speed, std::abs(context.dq(i)) / limits.dq_max(i));
    }
  }
  return {speed, torque};
}

TEST(JointLimitsConstraint, WithTheGainsAnImpedanceDrivenArmKeepsItsSpeedAndTorqueLimits) {
  // Without the lag-aware pieces the arm, lagging a reference that accelerates at q̈_max, closes
  // the lag past q̇_max once the reference cruises there, and joint 5 needs more than its τ_max.
  JointLimitsSettings off;
  off.lag_speed_fraction = 0.0;
  off.impedance_torque_fraction = 0.0;
  const auto [speed_off, torque_off] = drive_impedance_arm(off);
  EXPECT_GT(speed_off, 1.02);
  EXPECT_GT(torque_off, 1.0);
  // With them (the defaults): the measured speeds within 0.98 q̇_max, the impedance torques
  // within 0.95 τ_max (to the one-tick lag of the semi-implicit step).
  const auto [speed, torque] = drive_impedance_arm(JointLimitsSettings{});
  EXPECT_LE(speed, 0.98 * 1.001);
  EXPECT_LE(torque, 0.95 * 1.001);
}

TEST(CartesianLimitsConstraint, BoundsAreFifteenAndSixteenOnTheReference) {
  std::mt19937 rng(32);
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  CartesianLimits box;
  box.p_min << -1.0, -1.0, -1.0;
  box.p_max << 1.0, 1.0, 1.0;
  const CartesianLimitsConstraint constraint(box);
  for (int k = 0; k < 100; ++k) {
    TickContext context = random_context(rng, layout, limits);
    RowBuffers rows(constraint, layout);
    rows.write(constraint, context);
    for (int r = 0; r < 6; ++r) {
      EXPECT_EQ(rows.index(r), 7 + r);
      const double dt = context.dt, v = context.xdot_d_prev(r);
      // The tool's norm limit (1.7 m/s, 2.5 rad/s here) per component: / √3.
      const double norm =
          r < 3 ? limits.tool_linear_velocity_max : limits.tool_angular_velocity_max;
      // Both keep the solver's margin (kJointLimitsSolverMargin).
      const double keep = 1.0 - kJointLimitsSolverMargin;
      const double v_max = keep * std::min(box.xdot_max(r), norm / std::sqrt(3.0));
      double lo = std::max(-v_max, v - keep * box.xddot_max(r) * dt);
      double hi = std::min(v_max, v + keep * box.xddot_max(r) * dt);
      if (r < 3) {
        const double p = context.X_Wd_prev.translation()(r);
        const double a_b = 0.5 * box.xddot_max(r);
        lo =
            std::max(lo, std::max((box.p_min(r) - p) / dt,
                                  a_b * dt - std::sqrt(a_b * a_b * dt * dt +
                                                       2 * a_b * std::max(0.0, p - box.p_min(r)))));
        hi = std::min(hi,
                      std::min((box.p_max(r) - p) / dt,
                               -a_b * dt + std::sqrt(a_b * a_b * dt * dt +
                                                     2 * a_b * std::max(0.0, box.p_max(r) - p))));
      }
      if (lo <= hi) {
        EXPECT_NEAR(rows.bound_lower(r), lo, 1e-9);
        EXPECT_NEAR(rows.bound_upper(r), hi, 1e-9);
      }
    }
  }
  EXPECT_EQ(constraint.row_counts({Layout::kClassical, 7, 6}).bounds, 0);
  // Every ẋ_d inside the velocity rows keeps the norms: the worst is a corner of the box.
  TickContext at_rest(layout);
  at_rest.limits = &limits;
  CartesianLimits velocity_only = box;
  velocity_only.position = velocity_only.acceleration = false;
  const CartesianLimitsConstraint velocity_rows(velocity_only);
  RowBuffers rows(velocity_rows, layout);
  rows.write(velocity_rows, at_rest);
  // The norm limits, less the solver's margin.
  const double keep = 1.0 - kJointLimitsSolverMargin;
  EXPECT_NEAR(rows.bound_upper.head<3>().norm(), keep * limits.tool_linear_velocity_max, 1e-12);
  EXPECT_NEAR(rows.bound_upper.tail<3>().norm(), keep * limits.tool_angular_velocity_max, 1e-12);
  EXPECT_NEAR(rows.bound_lower.tail<3>().norm(), keep * limits.tool_angular_velocity_max, 1e-12);
  EXPECT_EQ(constraint.row_counts({Layout::kAugmented, 7, 3}).bounds, 3);
}

TEST(TorqueLimitsConstraint, RowsAreTheInverseDynamicsOfTheFiniteDifferenceAcceleration) {
  std::mt19937 rng(33);
  const robot::JointLimits limits = testing::panda_limits();
  for (Layout l : {Layout::kAugmented, Layout::kClassical}) {
    const VariableLayout layout{l, 7, 6};
    const TorqueLimitsConstraint constraint;
    for (int k = 0; k < 50; ++k) {
      TickContext context = random_context(rng, layout, limits);
      RowBuffers rows(constraint, layout);
      rows.write(constraint, context);
      const Eigen::VectorXd chi = random_vector(rng, layout.num_variables());
      // (19) with q̈ = (q̇ − q̇(t−Δt)) / Δt: τ within ±τ_max ⇔ lower ≤ C χ ≤ upper.
      const Eigen::VectorXd tau =
          context.H * (chi.head(7) - context.dq_d_prev) / context.dt + context.m;
      const double scale = tau.cwiseAbs().maxCoeff();
      EXPECT_LT((rows.C * chi - rows.lower - (tau + limits.tau_max)).norm(), 1e-9 * scale);
      EXPECT_LT((rows.upper - rows.C * chi - (limits.tau_max - tau)).norm(), 1e-9 * scale);
    }
  }
}

TEST(CartesianHalfSpaceConstraint, ReferenceDrivenIntoAPlaneStopsOnIt) {
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context(layout);
  context.limits = &limits;
  const Eigen::Vector3d normal = Eigen::Vector3d(0, 0, -1);  // allowed: z ≥ 0.1
  const CartesianHalfSpaceConstraint constraint({{normal, -0.1}}, 6.5);
  RowBuffers rows(constraint, layout);
  context.X_Wd_prev.translation() << 0.4, 0.0, 0.5;
  double min_z = 1.0;
  for (int k = 0; k < 3000; ++k) {
    rows.write(constraint, context);
    // The row's coefficient is nᵀ on ẋ_d's linear part; its bound written out.
    const double z = context.X_Wd_prev.translation().z();
    const double distance = -0.1 + z;
    EXPECT_NEAR(rows.upper(0),
                std::min(distance / context.dt, braking_velocity(distance, 6.5, context.dt)),
                1e-12);
    EXPECT_EQ(rows.C(0, 9), -1.0);
    // Command the largest admissible downward speed, within 6.5 m/s² of the previous one.
    const double v_prev = context.xdot_d_prev(2);
    const double vz = std::max({-rows.upper(0), -2.0, v_prev - 6.5 * context.dt});
    context.xdot_d_prev(2) = vz;
    context.X_Wd_prev.translation().z() += vz * context.dt;
    min_z = std::min(min_z, context.X_Wd_prev.translation().z());
  }
  EXPECT_GE(min_z, 0.1 - 1e-12);
  EXPECT_NEAR(context.X_Wd_prev.translation().z(), 0.1, 1e-3);
}

}  // namespace
}  // namespace ahqp::tasks
