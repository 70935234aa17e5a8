// The jerk-limited viability bound and the safe state's braking profile against a fine numerical
// integration of the stop, and closed loops that pick any velocity the bounds allow.
#include "task_test_support.hpp"

#include <ahqp/tasks/joint_limits_constraint.hpp>
#include <ahqp/tasks/velocity_interval.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace ahqp::tasks {
namespace {

using testing::RowBuffers;

// The farthest point (≥ 0) of the jerk-limited stop from (v, a), integrated with a 1 µs step: the
// jerk is −j until a reaches −decel (an a already below it is held), 0 while it is held, and +j
// once releasing at +j brings v and a to zero together.
double integrated_stop(double v, double a, double decel, double j) {
  const double h = 1e-6;
  double x = 0.0, farthest = 0.0;
  for (long k = 0; k < 100000000 && (v > 0.0 || a > 0.0); ++k) {
    double jerk = 0.0;
    if (a < 0.0 && v <= a * a / (2.0 * j)) {
      jerk = j;
    } else if (a > -decel) {
      jerk = -std::min(j, (a + decel) / h);
    }
    x += v * h + a * h * h / 2.0 + jerk * h * h * h / 6.0;
    v += a * h + jerk * h * h / 2.0;
    a += jerk * h;
    farthest = std::max(farthest, x);
  }
  return farthest;
}

TEST(Viability, StoppingDistanceIsTheIntegratedJerkLimitedStop) {
  std::mt19937 rng(40);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double decel = 3.75, j = 1875.0;
  for (int k = 0; k < 60; ++k) {
    const double v = 2.6 * (2 * unit(rng) - 1), a = 8.0 * (2 * unit(rng) - 1);
    const double expected = integrated_stop(v, a, decel, j);
    // 1 µs steps: the integration is good to about v h plus the switching instants.
    EXPECT_NEAR(stopping_distance(v, a, decel, j), expected, 1e-5 + 1e-4 * expected)
        << "v " << v << " a " << a;
  }
  EXPECT_EQ(stopping_distance(-1.0, -2.0, decel, j), 0.0);
  // Without jerk the braking distance v²/(2 decel) is approached.
  EXPECT_NEAR(stopping_distance(2.0, 0.0, decel, 1e9), 4.0 / (2 * decel), 1e-5);
}

TEST(Viability, BoundIsTheLargestVelocityWhoseStopEndsAtTheLimit) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double dt = 1e-3, j_max = 3750.0, j = 0.5 * j_max, decel = 3.75, max = 1.0;
  int cut = 0;
  for (int k = 0; k < 400; ++k) {
    const double v_prev = 2.0 * unit(rng), a_prev = 7.5 * (2 * unit(rng) - 1);
    // Place the reference where its stop from v_prev, a_prev just fits, plus up to 2 mm.
    const double p = max - stopping_distance(v_prev, a_prev, decel, j) - 0.002 * unit(rng);
    const VelocityInterval interval =
        viability_interval(p, -1e3, max, v_prev, a_prev, decel, j, j_max, dt);
    const VelocityInterval reach = jerk_interval(v_prev, a_prev, j_max, dt);
    if (interval.hi >= reach.hi) continue;  // not cut inside the reachable interval
    ++cut;
    // At hi the stop fits, 1e-7 rad/s above it does not (the integration is the reference).
    const double v = interval.hi, a = (v - v_prev) / dt;
    EXPECT_LE(p + v * dt + integrated_stop(v, a, decel, j), max + 2e-6);
    const double v_up = v + 1e-6, a_up = (v_up - v_prev) / dt;
    EXPECT_GT(p + v_up * dt + integrated_stop(v_up, a_up, decel, j), max - 2e-6);
  }
  EXPECT_GT(cut, 50);
}

TEST(Viability, AnyVelocityTheJointBoundsAllowKeepsEveryLimit) {
  // Each tick a random velocity inside the written bound (often one of its ends), for 20 s per
  // joint from rest in mid-range: position, velocity, acceleration and jerk are never exceeded.
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  JointLimitsSettings settings;
  settings.tracking_error_max = 0.0;  // no measured arm here: the robot's limits only
  const JointLimitsConstraint constraint(settings);
  RowBuffers rows(constraint, layout);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  TickContext context(layout);
  context.limits = &limits;
  context.q_d_prev = 0.5 * (limits.q_min + limits.q_max);
  Eigen::VectorXd worst = Eigen::VectorXd::Zero(4);
  Eigen::VectorXd at_limit = Eigen::VectorXd::Zero(7);
  const double dt = context.dt;
  for (int k = 0; k < 20000; ++k) {
    rows.write(constraint, context);
    for (int i = 0; i < 7; ++i) {
      const double lo = rows.bound_lower(i), hi = rows.bound_upper(i);
      ASSERT_LE(lo, hi) << "joint " << i << " tick " << k;
      // Long pushes to one end (so the joints reach their limits), random points in between.
      const double u = unit(rng);
      const bool up = std::fmod(k * dt + 0.7 * i, 6.0) < 3.0;
      const double dq = u < 0.8 ? (up ? hi : lo) : lo + (hi - lo) * unit(rng);
      const double ddq = (dq - context.dq_d_prev(i)) / dt;
      const double dddq = (ddq - context.ddq_d_prev(i)) / dt;
      const double q = context.q_d_prev(i) + dq * dt;
      const double range = limits.q_max(i) - limits.q_min(i);
      worst(0) = std::max({worst(0), (q - limits.q_max(i)) / range, (limits.q_min(i) - q) / range});
      worst(1) = std::max(worst(1), std::abs(dq) / limits.dq_max(i) - 1.0);
      worst(2) = std::max(worst(2), std::abs(ddq) / limits.ddq_max(i) - 1.0);
      worst(3) = std::max(worst(3), std::abs(dddq) / limits.dddq_max(i) - 1.0);
      at_limit(i) =
          std::max(at_limit(i), std::max(q - limits.q_max(i), limits.q_min(i) - q) + 0.01);
      context.ddq_d_prev(i) = ddq;
      context.dq_d_prev(i) = dq;
      context.q_d_prev(i) = q;
    }
  }
  for (int c = 0; c < 4; ++c) EXPECT_LE(worst(c), 1e-9) << "quantity " << c;
  // Not vacuous: every joint came within 1 cm of a position limit.
  for (int i = 0; i < 7; ++i) EXPECT_GT(at_limit(i), 0.0) << "joint " << i;
}

TEST(BrakingStep, StopsWithinTheAccelerationAndJerkLimitsAndHolds) {
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double dt = 1e-3, a_max = 7.5, j = 3750.0;
  for (int k = 0; k < 300; ++k) {
    double v = 2.175 * (2 * unit(rng) - 1), a = a_max * (2 * unit(rng) - 1);
    const double v0 = v, a0 = a;
    double x = 0.0;
    int ticks = 0;
    for (; ticks < 5000 && (v != 0.0 || a != 0.0); ++ticks) {
      const double v_next = braking_step(v, a, a_max, j, dt);
      const double a_next = (v_next - v) / dt;
      ASSERT_LE(std::abs(a_next), a_max * (1 + 1e-12)) << "from " << v0 << ", " << a0;
      ASSERT_LE(std::abs(a_next - a), j * dt * (1 + 1e-9)) << "from " << v0 << ", " << a0;
      x += v_next * dt;
      v = v_next;
      a = a_next;
    }
    // At rest, and within the time of a stop at a_max plus the two jerk ramps (and a tick).
    ASSERT_EQ(v, 0.0);
    EXPECT_LE(ticks * dt, std::abs(v0) / a_max + 2 * a_max / j + std::abs(a0) / j + 2 * dt);
    // It travels no farther than the continuous stop at the same limits (plus a tick's motion).
    const double s = v0 >= 0 ? 1.0 : -1.0;
    EXPECT_LE(s * x, stopping_distance(s * v0, s * a0, a_max, j) + std::abs(v0) * dt + 1e-12);
    // Held once at rest.
    EXPECT_EQ(braking_step(0.0, 0.0, a_max, j, dt), 0.0);
  }
}

}  // namespace
}  // namespace ahqp::tasks
