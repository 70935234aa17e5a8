#include <ahqp/sim/force_impulse.hpp>

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

namespace ahqp::sim {
namespace {

// Integrates the force as the plant sees it: held constant over each 1 ms tick (left point).
Eigen::Vector3d integrate_per_tick(const DisturbanceSchedule& schedule, double t_end) {
  const double dt = 1e-3;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k * dt < t_end; ++k) sum += schedule.force(k * dt) * dt;
  return sum;
}

TEST(ForceImpulse, RectangleIntegratesToForceTimesDuration) {
  ForceImpulse push;
  push.start_time = 0.2005;  // between ticks: exactly 150 ticks fall inside
  push.duration = 0.15;
  push.direction = Eigen::Vector3d(0, 2, 0);  // normalised on use
  push.magnitude = 30.0;
  push.profile = ImpulseProfile::kRectangle;
  const DisturbanceSchedule schedule({push});
  const Eigen::Vector3d J = integrate_per_tick(schedule, 1.0);
  EXPECT_NEAR(J.y(), 30.0 * 0.15, 1e-9);
  EXPECT_NEAR(J.x(), 0.0, 1e-15);
  EXPECT_LT((push.impulse() - Eigen::Vector3d(0, 4.5, 0)).norm(), 1e-12);
  EXPECT_EQ(push.force(0.2004), Eigen::Vector3d::Zero());
  EXPECT_EQ(push.force(0.3506), Eigen::Vector3d::Zero());
  EXPECT_NEAR(push.force(0.3).norm(), 30.0, 1e-12);
}

TEST(ForceImpulse, HalfSineIntegratesToTwoOverPiTimesPeakTimesDuration) {
  ForceImpulse push;
  push.start_time = 0.5005;
  push.duration = 0.1;
  push.direction = Eigen::Vector3d(1, 0, -1);
  push.magnitude = 20.0;
  push.profile = ImpulseProfile::kHalfSine;
  const DisturbanceSchedule schedule({push});
  const double expected = 2.0 * 20.0 * 0.1 / std::numbers::pi;
  // The tick sum of the half sine differs from the integral by a relative O((π dt / T)² / 12).
  EXPECT_NEAR(integrate_per_tick(schedule, 2.0).norm(), expected, 5e-4);
  EXPECT_NEAR(push.impulse().norm(), expected, 1e-12);
  EXPECT_NEAR(push.force(0.5505).norm(), 20.0, 1e-9);  // the peak at mid-push
}

TEST(ForceImpulse, OverlappingPushesAdd) {
  ForceImpulse a, b;
  a.start_time = 0.0;
  a.duration = 1.0;
  a.profile = ImpulseProfile::kRectangle;
  a.magnitude = 5.0;
  b = a;
  b.direction = Eigen::Vector3d::UnitZ();
  b.magnitude = 12.0;
  const DisturbanceSchedule schedule({a, b});
  EXPECT_NEAR(schedule.force(0.5).norm(), 13.0, 1e-12);
}

TEST(ForceImpulse, InvalidPushNamesIndexAndField) {
  ForceImpulse good, bad;
  bad.duration = 0.0;
  try {
    DisturbanceSchedule schedule({good, bad});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("impulse 1"), std::string::npos) << what;
    EXPECT_NE(what.find("duration"), std::string::npos) << what;
  }
  bad = good;
  bad.direction.setZero();
  EXPECT_NE(bad.validate().find("direction"), std::string::npos);
}

}  // namespace
}  // namespace ahqp::sim
