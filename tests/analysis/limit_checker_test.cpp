#include <ahqp/analysis/limit_checker.hpp>

#include "log_fixtures.hpp"

#include <gtest/gtest.h>

#include <limits>

#include <cmath>

namespace ahqp::analysis {
namespace {

using testing::cosine_run;
using testing::panda_like_limits;

// Peaks of the cosine run (amplitude a, ω): velocity aω, acceleration aω², jerk aω³, and
// aω²/dt at the first tick (from rest). With a = 0.05, ω = 3 every peak is well inside the limits.
TEST(LimitChecker, MotionInsideTheLimitsHasNoViolation) {
  const RunLog log = cosine_run(0.05, 3.0, 3000);
  const LimitCheckReport report = check_limits(log, panda_like_limits());
  EXPECT_EQ(report.ticks, 3000);
  EXPECT_EQ(report.violation_count, 0);
  EXPECT_EQ(report.max_excess, 0.0);
  EXPECT_EQ(report.tau_saturated_ticks, 0);
  EXPECT_EQ(report.rate_limited_ticks, 0);
}

TEST(LimitChecker, VelocityBeyondTheLimitIsFoundWhereTheAnalyticPeakIs) {
  // Peak velocity aω = 1.1 × 2.175 on joints 1-4 (limit 2.175) but below 2.61 on joints 5-7.
  const double omega = 1.0;
  const double a = 1.1 * 2.175 / omega;
  const RunLog log = cosine_run(a, omega, 3200);  // t up to 3.2 s > π / ω / 2
  LimitCheckSettings settings;
  settings.max_reported = 100000;
  const LimitCheckReport report = check_limits(log, panda_like_limits(), settings);
  ASSERT_GT(report.violation_count, 0);
  double worst = 0.0;
  for (const LimitViolation& v : report.violations) {
    if (v.quantity != "dq_d") continue;
    EXPECT_LT(v.joint, 4);
    // |aω sin ωt| > 2.175 only where sin ωt > 1/1.1.
    EXPECT_GT(std::sin(omega * log.samples[v.tick].t), 1.0 / 1.1 - 1e-9);
    worst = std::max(worst, v.excess);
  }
  EXPECT_NEAR(worst, 0.1, 1e-6);        // the peak, 10 % beyond
  EXPECT_GE(report.max_excess, worst);  // positions are exceeded too (2a > the ranges)
}

TEST(LimitChecker, AnEditedLogIsFlaggedAtTheEditedTickJointAndQuantity) {
  RunLog log = cosine_run(0.05, 3.0, 1000);
  log.samples[500].tau[5] = 13.0;  // τ_max of joint 6 is 12 N·m
  const LimitCheckReport report = check_limits(log, panda_like_limits());
  bool found_tau = false, found_rate = false;
  for (const LimitViolation& v : report.violations) {
    if (v.tick == 500 && v.joint == 5 && v.quantity == "tau") {
      found_tau = true;
      EXPECT_DOUBLE_EQ(v.value, 13.0);
      EXPECT_DOUBLE_EQ(v.limit, 12.0);
      EXPECT_NEAR(v.excess, 1.0 / 12.0, 1e-12);
    }
    if (v.joint == 5 && v.quantity == "dtau" && (v.tick == 500 || v.tick == 501)) found_rate = true;
  }
  EXPECT_TRUE(found_tau);
  EXPECT_TRUE(found_rate);  // a 13 N·m step in 1 ms is 13 000 N·m/s
  EXPECT_GE(report.tau_saturated_ticks, 1);
}

TEST(LimitChecker, PositionOutsideTheRangeAndNonFiniteValuesAreViolations) {
  RunLog log = cosine_run(0.05, 3.0, 100);
  log.samples[10].q_d[3] = -0.05;  // q_max of joint 4 is −0.0698
  log.samples[20].dq_d[0] = std::nan("");
  const LimitCheckReport report = check_limits(log, panda_like_limits());
  bool position = false, nan = false;
  for (const LimitViolation& v : report.violations) {
    if (v.tick == 10 && v.joint == 3 && v.quantity == "q_d") {
      position = true;
      EXPECT_NEAR(v.excess, (0.0698 - 0.05) / (3.0718 - 0.0698), 1e-12);
    }
    if (v.tick == 20 && v.joint == 0 && v.quantity == "dq_d") nan = true;
  }
  EXPECT_TRUE(position);
  EXPECT_TRUE(nan);
}

// A non-finite Cartesian reference is a violation even when the model states no tool limits
// (before, a NaN in x_d went unreported).
TEST(LimitChecker, NonFiniteCartesianReferencesAreViolations) {
  RunLog log = cosine_run(0.05, 3.0, 100);
  EXPECT_EQ(check_limits(log, panda_like_limits()).violation_count, 0);
  log.samples[30].x_d[1] = std::nan("");
  log.samples[40].xdot_d[4] = std::numeric_limits<double>::infinity();
  const LimitCheckReport report = check_limits(log, panda_like_limits());
  bool x_d = false, xdot_d = false;
  for (const LimitViolation& v : report.violations) {
    x_d |= v.tick == 30 && v.quantity == "x_d";
    xdot_d |= v.tick == 40 && v.quantity == "xdot_d";
  }
  EXPECT_TRUE(x_d);
  EXPECT_TRUE(xdot_d);
}

TEST(LimitChecker, StartingAtSpeedIsAnAccelerationFromRest) {
  // Starting at 1 rad/s: the first tick jumps from rest by 1 rad/s in 1 ms (1000 rad/s²).
  RunLog log = cosine_run(0.05, 3.0, 10);
  for (auto& s : log.samples) s.dq_d.array() += 1.0;
  const LimitCheckReport at_rest = check_limits(log, panda_like_limits());
  bool first = false;
  for (const LimitViolation& v : at_rest.violations) first |= v.tick == 0 && v.quantity == "ddq_d";
  EXPECT_TRUE(first);
  LimitCheckSettings settings;
  settings.at_rest_before_start = false;
  const LimitCheckReport free_start = check_limits(log, panda_like_limits(), settings);
  EXPECT_EQ(free_start.violation_count, 0);
}

TEST(LimitChecker, StatusFlagsCountEngagements) {
  RunLog log = cosine_run(0.05, 3.0, 10);
  log.samples[3].status = "optimal+rate_limited";
  log.samples[4].status = "optimal+tau_saturated+rate_limited";
  const LimitCheckReport report = check_limits(log, panda_like_limits());
  EXPECT_EQ(report.rate_limited_ticks, 2);
  EXPECT_EQ(report.tau_saturated_ticks, 1);
}

TEST(LimitChecker, ToolVelocityNorms) {
  RunLog log = cosine_run(0.05, 3.0, 10);
  log.samples[7].xdot_d << 1.0, 1.0, 1.0, 0, 0, 0;  // ‖·‖ = 1.732 > 1.7
  const LimitCheckReport report = check_limits(log, panda_like_limits());
  ASSERT_EQ(report.violation_count, 1);
  EXPECT_EQ(report.violations[0].quantity, "xdot_d_linear");
  EXPECT_EQ(report.violations[0].joint, -1);
  EXPECT_NEAR(report.violations[0].value, std::sqrt(3.0), 1e-12);
}

}  // namespace
}  // namespace ahqp::analysis
