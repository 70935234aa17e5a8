#include <ahqp/sim/human_hand.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ahqp::sim {
namespace {

HumanHandSettings pull_up_settings() {
  HumanHandSettings s;
  s.waypoints = {{1.0, Eigen::Vector3d::Zero()}, {2.0, Eigen::Vector3d(0, 0, 0.08)}};
  s.relative_to_grasp = true;
  s.stiffness = 400.0;
  s.damping = 25.0;
  s.grasp_time = 0.5;
  s.release_time = 3.0;
  s.force_limit = 1000.0;
  return s;
}

TEST(HumanHand, SpringDamperLawInsideTheGrasp) {
  HumanHand hand(pull_up_settings());
  const Eigen::Vector3d p0(0.4, 0.1, 0.3);
  // At the grasp the path is latched to the robot point: no force at rest.
  EXPECT_LT(hand.force(0.5, p0, Eigen::Vector3d::Zero()).norm(), 1e-12);
  // Mid-path (t = 1.5: the minimum-jerk blend is at half, moving at 1.875 × 0.08 m/s).
  const Eigen::Vector3d p(0.41, 0.1, 0.31), v(0.0, 0.02, -0.01);
  const Eigen::Vector3d p_h = p0 + Eigen::Vector3d(0, 0, 0.04);
  const Eigen::Vector3d v_h(0, 0, 1.875 * 0.08);
  const Eigen::Vector3d expected = 400.0 * (p_h - p) - 25.0 * (v - v_h);
  EXPECT_LT((hand.force(1.5, p, v) - expected).norm(), 1e-9);
  EXPECT_LT((hand.hand_position(1.5) - p_h).norm(), 1e-12);
}

TEST(HumanHand, NoForceOutsideTheGrasp) {
  HumanHand hand(pull_up_settings());
  const Eigen::Vector3d p(0.4, 0, 0.3), v(0.1, 0, 0);
  EXPECT_EQ(hand.force(0.49, p, v), Eigen::Vector3d::Zero());
  hand.force(0.5, p, v);
  EXPECT_NE(hand.force(2.9, p, v), Eigen::Vector3d::Zero());
  EXPECT_EQ(hand.force(3.0, p, v), Eigen::Vector3d::Zero());
  EXPECT_FALSE(hand.grasping(3.5));
}

TEST(HumanHand, ForceNormSaturatesAtTheLimitKeepingItsDirection) {
  HumanHandSettings s = pull_up_settings();
  s.relative_to_grasp = false;
  s.waypoints = {{0.0, Eigen::Vector3d(0.5, 0.0, 0.5)}};
  s.force_limit = 30.0;
  HumanHand hand(s);
  const Eigen::Vector3d p(0.5, 0.3, 0.1);  // 0.5 m away: the spring alone would pull 200 N
  const Eigen::Vector3d raw = 400.0 * (Eigen::Vector3d(0.5, 0, 0.5) - p);
  const Eigen::Vector3d f = hand.force(1.0, p, Eigen::Vector3d::Zero());
  EXPECT_NEAR(f.norm(), 30.0, 1e-9);
  EXPECT_NEAR(f.normalized().dot(raw.normalized()), 1.0, 1e-12);
  // Below the limit the law is not scaled.
  const Eigen::Vector3d near(0.5, 0.01, 0.5);
  EXPECT_LT((hand.force(1.0, near, Eigen::Vector3d::Zero()) -
             400.0 * (Eigen::Vector3d(0.5, 0, 0.5) - near))
                .norm(),
            1e-12);
}

TEST(HumanHand, LinearInterpolationHasConstantVelocityAndSmoothStopsAtWaypoints) {
  HumanHandSettings s = pull_up_settings();
  s.relative_to_grasp = false;
  s.interpolation = HandInterpolation::kLinear;
  HumanHand linear(s);
  EXPECT_NEAR(linear.hand_position(1.25).z(), 0.02, 1e-12);
  EXPECT_NEAR(linear.hand_velocity(1.9).z(), 0.08, 1e-12);
  s.interpolation = HandInterpolation::kSmooth;
  HumanHand smooth(s);
  EXPECT_NEAR(smooth.hand_velocity(1.0 + 1e-9).z(), 0.0, 1e-9);
  EXPECT_NEAR(smooth.hand_velocity(2.0 - 1e-9).z(), 0.0, 1e-9);
  // The velocity is the time derivative of the position (central difference).
  const double h = 1e-6;
  for (double t : {1.1, 1.37, 1.8}) {
    const double fd = (smooth.hand_position(t + h).z() - smooth.hand_position(t - h).z()) / (2 * h);
    EXPECT_NEAR(smooth.hand_velocity(t).z(), fd, 1e-7);
  }
  EXPECT_NEAR(smooth.hand_position(5.0).z(), 0.08, 1e-15);
}

TEST(HumanHand, InvalidSettingsNameTheField) {
  HumanHandSettings s = pull_up_settings();
  s.waypoints[1].t = 0.5;
  try {
    HumanHand hand(s);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("waypoints[1].t"), std::string::npos) << e.what();
  }
  s = pull_up_settings();
  s.stiffness = -1.0;
  EXPECT_NE(s.validate().find("stiffness"), std::string::npos);
  s = pull_up_settings();
  s.release_time = 0.1;
  EXPECT_NE(s.validate().find("release_time"), std::string::npos);
}

// Issue 12.7: the easing-off person waits for a robot that does not follow (the force stays near
// k · max_lag instead of growing along the path), walks the path at its own pace with a tool that
// follows, and lets the force decay after the path.
// The largest force of the hand on a tool held still at p from t = 0.5 s for 2.4 s.
double peak_force_on_a_held_tool(HumanHand& hand, const Eigen::Vector3d& p) {
  double peak = 0.0;
  for (int k = 0; k <= 2400; ++k)
    peak = std::max(peak, hand.force(0.5 + 1e-3 * k, p, Eigen::Vector3d::Zero()).norm());
  return peak;
}

TEST(HumanHand, EasingHandWaitsForARobotThatDoesNotFollow) {
  HumanHandSettings s = pull_up_settings();
  s.model = HandModel::kEasing;
  s.max_lag = 0.02;
  s.relax_time = 0.2;
  s.waypoints = {{1.0, Eigen::Vector3d::Zero()}, {2.0, Eigen::Vector3d(0, 0, 0.2)}};
  HumanHand stuck(s);
  const Eigen::Vector3d p0(0.4, 0.0, 0.3);
  const double peak = peak_force_on_a_held_tool(stuck, p0);
  // The spring hand would pull 400 N/m · 0.2 m = 80 N; this one stops at the lag it accepts.
  EXPECT_LE(peak, 400.0 * 0.02 + 1e-6);
  EXPECT_GT(peak, 0.5 * 400.0 * 0.02);
  EXPECT_LT(stuck.path_end_time(), 0.0);  // never done: the robot did not follow

  HumanHand followed(s);
  Eigen::Vector3d p = p0;
  for (int k = 0; k <= 2500; ++k) {
    const double t = 0.5 + 1e-3 * k;
    followed.force(t, p, Eigen::Vector3d::Zero());
    p = followed.hand_position(t);  // a robot that follows the hand exactly
  }
  EXPECT_NEAR(followed.path_end_time(), 2.0, 2e-3);
  EXPECT_NEAR((p - p0).z(), 0.2, 1e-9);
  // After the path the set point follows a tool that stayed 10 mm short: the force decays with
  // relax_time (e^{-1} after 0.2 s).
  HumanHand relaxing(s);
  Eigen::Vector3d q = p0;
  for (int k = 0; k <= 1600; ++k) {
    const double t = 0.5 + 1e-3 * k;
    relaxing.force(t, q, Eigen::Vector3d::Zero());
    q = relaxing.hand_position(t);
  }
  const Eigen::Vector3d short_of = q - Eigen::Vector3d(0, 0, 0.01);
  const double f0 = relaxing.force(2.1001, short_of, Eigen::Vector3d::Zero()).norm();
  double f = f0;
  for (int k = 1; k <= 200; ++k)
    f = relaxing.force(2.1001 + 1e-3 * k, short_of, Eigen::Vector3d::Zero()).norm();
  EXPECT_NEAR(f / f0, std::exp(-1.0), 0.02);
}

// Issue 12.7: with max_push the person waits at the same force whatever their arm's stiffness
// (with max_lag alone a 250 N/m arm waited at 5 N and a 2000 N/m one pushed 40 N).
TEST(HumanHand, EasingHandWithMaxPushWaitsAtThatForceForAnyStiffness) {
  for (double k : {250.0, 500.0, 2000.0}) {
    HumanHandSettings s = pull_up_settings();
    s.model = HandModel::kEasing;
    s.stiffness = k;
    s.damping = 0.0;
    s.max_push = 10.0;
    s.waypoints = {{1.0, Eigen::Vector3d::Zero()}, {2.0, Eigen::Vector3d(0, 0, 0.2)}};
    HumanHand stuck(s);
    const double peak = peak_force_on_a_held_tool(stuck, Eigen::Vector3d(0.4, 0.0, 0.3));
    EXPECT_LE(peak, 10.0 + 1e-6) << k << " N/m";
    EXPECT_GT(peak, 9.0) << k << " N/m";  // it approaches the force it accepts
  }
  HumanHandSettings bad = pull_up_settings();
  bad.model = HandModel::kEasing;
  bad.max_push = -1.0;
  EXPECT_NE(bad.validate().find("max_push"), std::string::npos);
}

TEST(HumanHand, EasingSettingsAreChecked) {
  HumanHandSettings s = pull_up_settings();
  s.model = HandModel::kEasing;
  s.max_lag = 0.0;
  EXPECT_NE(s.validate().find("max_lag"), std::string::npos);
  s.max_lag = 0.05;
  s.relax_time = -1.0;
  EXPECT_NE(s.validate().find("relax_time"), std::string::npos);
}

}  // namespace
}  // namespace ahqp::sim
