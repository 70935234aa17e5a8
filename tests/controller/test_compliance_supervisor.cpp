// The supervisor's threshold, hysteresis and dwell logic on synthetic e_q signals.
#include <ahqp/controller/compliance_supervisor.hpp>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include <cmath>

namespace ahqp::controller {
namespace {

TEST(ComplianceSupervisor, ShortExcursionAboveThresholdDoesNotSwitch) {
  SupervisorSettings settings;
  settings.offset_time = 0.5;    // the static offset is opt-in (off by default)
  settings.identify_time = 0.0;  // these signals start at once
  ComplianceSupervisor supervisor(settings);
  const double dt = 1e-3;
  // Above the threshold for a little less than the dwell time, twice, with a dip between.
  const int above_ticks = static_cast<int>(settings.dwell_on / dt) - 5;
  double t = 0.0;
  for (int repeat = 0; repeat < 2; ++repeat) {
    for (int k = 0; k < above_ticks; ++k) {
      EXPECT_FALSE(supervisor.update(t += dt, dt, 2 * settings.threshold));
    }
    EXPECT_FALSE(supervisor.update(t += dt, dt, 0.5 * settings.threshold));
  }
  EXPECT_EQ(supervisor.behaviour(), Behaviour::kConstrained);
  EXPECT_EQ(supervisor.num_events(), 0);
}

TEST(ComplianceSupervisor, SustainedErrorSwitchesAfterTheDwellAndBackWithHysteresis) {
  SupervisorSettings settings;
  settings.offset_time = 0.5;    // the static offset is opt-in (off by default)
  settings.identify_time = 0.0;  // these signals start at once
  ComplianceSupervisor supervisor(settings);
  const double dt = 1e-3;
  double t = 0.0;
  int switch_tick = -1;
  for (int k = 0; k < 1000 && switch_tick < 0; ++k) {
    if (supervisor.update(t += dt, dt, 2 * settings.threshold)) switch_tick = k;
  }
  // The dwell is counted in ticks of dt: switched on the tick where dwell_on was reached.
  EXPECT_NEAR((switch_tick + 1) * dt, settings.dwell_on, 1.5 * dt);
  EXPECT_EQ(supervisor.behaviour(), Behaviour::kFree);
  // Between release and threshold (the hysteresis band) it stays free however long.
  for (int k = 0; k < 5000; ++k) {
    EXPECT_FALSE(supervisor.update(t += dt, dt, 0.5 * (settings.threshold + settings.release)));
  }
  int back_tick = -1;
  for (int k = 0; k < 2000 && back_tick < 0; ++k) {
    if (supervisor.update(t += dt, dt, 0.5 * settings.release)) back_tick = k;
  }
  EXPECT_NEAR((back_tick + 1) * dt, settings.dwell_off, 1.5 * dt);
  ASSERT_EQ(supervisor.num_events(), 2);
  EXPECT_EQ(supervisor.event(0).to, Behaviour::kFree);
  EXPECT_EQ(supervisor.event(1).to, Behaviour::kConstrained);
  EXPECT_NEAR(supervisor.event(0).t, settings.dwell_on, 1.5 * dt);
}

TEST(ComplianceSupervisor, RingKeepsTheNewestEvents) {
  SupervisorSettings settings;
  settings.offset_time = 0.5;    // the static offset is opt-in (off by default)
  settings.identify_time = 0.0;  // these signals start at once
  settings.dwell_on = settings.dwell_off = 0.0;
  ComplianceSupervisor supervisor(settings, 4);
  double t = 0.0;
  for (int k = 0; k < 10; ++k) {
    supervisor.update(t += 1.0, 1e-3, k % 2 == 0 ? 1.0 : 0.0);
  }
  EXPECT_EQ(supervisor.num_events(), 10);
  EXPECT_EQ(supervisor.event(3).t, 10.0);
  EXPECT_EQ(supervisor.event(0).t, 7.0);
  const SupervisorSettings inverted{true, 0.01, 0.02, 0.1, 0.1};
  EXPECT_FALSE(inverted.valid());
}

}  // namespace
// The static offset: a constant q − q_d at rest (an unmodelled load) is learned with the time
// constant offset_time, a push on top of it is judged against it, and a slowly growing pull is
// not learned.
TEST(ComplianceSupervisor, LearnsAStaticOffsetAtRestAndJudgesAPushAgainstIt) {
  SupervisorSettings settings;
  settings.offset_time = 0.5;    // the static offset is opt-in (off by default)
  settings.identify_time = 0.0;  // these signals start at once
  ComplianceSupervisor supervisor(settings, 16, 2);
  const double dt = 1e-3;
  const Eigen::Vector2d q_d = Eigen::Vector2d::Zero();
  const Eigen::Vector2d sag(0.8 * settings.threshold, -0.3 * settings.threshold);
  ASSERT_LE(settings.offset_time, 0.9);
  double t = 0.0;
  for (int k = 0; k < 5000; ++k) supervisor.update(t += dt, dt, sag, q_d);
  // 5 s, at least 5 offset time constants: within e^-5 (after the 0.1 s it takes to be at rest).
  EXPECT_LT((supervisor.offset() - sag).cwiseAbs().maxCoeff(), 0.01 * settings.threshold);
  EXPECT_LT(supervisor.deviation(), 0.01 * settings.threshold);
  // A step of 0.6 threshold on top: without the offset 1.4 thresholds (would switch), against
  // it 0.6: no switch however long, and the offset is not learned while it rises.
  const Eigen::Vector2d pushed = sag + Eigen::Vector2d(0.6 * settings.threshold, 0.0);
  const Eigen::Vector2d offset_before = supervisor.offset();
  for (int k = 0; k < 50; ++k) EXPECT_FALSE(supervisor.update(t += dt, dt, pushed, q_d));
  EXPECT_LT((supervisor.offset() - offset_before).norm(), 1e-3 * settings.threshold);
  // A step of 1.5 thresholds on top of the offset switches after the dwell, and the offset stays.
  const Eigen::Vector2d pulled = sag + Eigen::Vector2d(1.5 * settings.threshold, 0.0);
  int switch_tick = -1;
  for (int k = 0; k < 1000 && switch_tick < 0; ++k) {
    if (supervisor.update(t += dt, dt, pulled, q_d)) switch_tick = k;
  }
  EXPECT_NEAR((switch_tick + 1) * dt, settings.dwell_on, 1.5 * dt);
  EXPECT_LT((supervisor.offset() - offset_before).cwiseAbs().maxCoeff(), 0.05 * settings.threshold);
}

TEST(ComplianceSupervisor, ASlowRampIsNotLearnedAndTheOffsetIsCapped) {
  SupervisorSettings settings;
  settings.offset_time = 0.5;    // the static offset is opt-in (off by default)
  settings.identify_time = 0.0;  // these signals start at once
  ComplianceSupervisor supervisor(settings, 16, 1);
  const double dt = 1e-3;
  const Eigen::VectorXd q_d = Eigen::VectorXd::Zero(1);
  Eigen::VectorXd q(1);
  double t = 0.0;
  // A ramp at 5 × rest_rate (a person's force growing): never at rest, so never learned, and it
  // switches once it has been above the threshold for the dwell.
  const double rate = 5.0 * settings.rest_rate;
  int switch_tick = -1;
  for (int k = 0; k < 20000 && switch_tick < 0; ++k) {
    q(0) = rate * (k + 1) * dt;
    if (supervisor.update(t += dt, dt, q, q_d)) switch_tick = k;
    EXPECT_LT(std::abs(supervisor.offset()(0)), 1e-3 * settings.threshold);
  }
  EXPECT_NEAR((switch_tick + 1) * dt, settings.threshold / rate + settings.dwell_on, 2 * dt);
  // A constant error larger than the cap, at rest from the start: learned up to the cap only.
  supervisor.reset();
  q(0) = 0.9 * settings.threshold;
  settings.offset_limit = 0.25 * settings.threshold;
  supervisor.settings() = settings;
  for (int k = 0; k < 5000; ++k) supervisor.update(t += dt, dt, q, q_d);
  EXPECT_NEAR(supervisor.offset()(0), settings.offset_limit, 1e-12);
}

TEST(ComplianceSupervisor, JointWeightsJudgeTheTorqueNotTheAngle) {
  // Two joints: joint 0 three times stiffer than the reference (w = 3), joint 1 half (w = 0.5).
  // The same external torque deflects joint 0 by a third and joint 1 by twice the reference's
  // angle: both must switch exactly when the reference robot would, and the offset is returned
  // in the joint's own radians.
  SupervisorSettings settings;
  settings.offset_time = 0.5;    // the static offset is opt-in (off by default)
  settings.identify_time = 0.0;  // these signals start at once
  settings.offset_time = 0.0;
  const double dt = 1e-3;
  Eigen::VectorXd weights(2);
  weights << 3.0, 0.5;
  for (int joint = 0; joint < 2; ++joint) {
    ComplianceSupervisor supervisor(settings, 16, 2);
    ASSERT_TRUE(supervisor.set_joint_weights(weights));
    const Eigen::VectorXd q_d = Eigen::VectorXd::Zero(2);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(2);
    // Just above the threshold in reference radians: switches after the dwell.
    q(joint) = 1.01 * settings.threshold / weights(joint);
    int ticks = 0;
    double t = 0.0;
    while (!supervisor.update(t += dt, dt, q, q_d) && ticks < 10000) ++ticks;
    EXPECT_NEAR((ticks + 1) * dt, settings.dwell_on, 1.5 * dt) << "joint " << joint;
    EXPECT_NEAR(supervisor.deviation(), 1.01 * settings.threshold, 1e-12);
    // Just below it: never switches.
    ComplianceSupervisor below(settings, 16, 2);
    below.set_joint_weights(weights);
    q(joint) = 0.99 * settings.threshold / weights(joint);
    bool switched = false;
    for (int k = 0; k < 2000; ++k) switched = below.update(k * dt, dt, q, q_d) || switched;
    EXPECT_FALSE(switched) << "joint " << joint;
  }
  // The learned offset comes back in rad: w o_weighted / w.
  SupervisorSettings learning;
  learning.offset_time = 0.5;    // the static offset is opt-in (off by default)
  learning.identify_time = 0.0;  // these signals start at once
  ComplianceSupervisor supervisor(learning, 16, 2);
  supervisor.set_joint_weights(weights);
  Eigen::VectorXd q(2);
  q << 0.002, 0.004;  // at rest, weighted 6 and 2 mrad: under the cap of 10
  for (int k = 0; k < 10000; ++k) supervisor.update(k * dt, dt, q, Eigen::VectorXd::Zero(2));
  EXPECT_NEAR(supervisor.offset()(0), 0.002, 1e-9);
  EXPECT_NEAR(supervisor.offset()(1), 0.004, 1e-9);
  // Refused: a wrong size, a negative or a NaN weight.
  EXPECT_FALSE(supervisor.set_joint_weights(Eigen::VectorXd::Ones(3)));
  EXPECT_FALSE(supervisor.set_joint_weights(-weights));
  weights(1) = std::nan("");
  EXPECT_FALSE(supervisor.set_joint_weights(weights));
}

TEST(ComplianceSupervisor, IdentifiesAnUnknownLoadAtTheStartAndStillSwitchesOnAPushAfter) {
  // An unknown load holds 30 mrad from the start (above the threshold and the offset cap): the
  // identification window learns it without switching; after the window a further 15 mrad held
  // (a person) switches after the dwell, judged against the identified offset.
  SupervisorSettings settings;
  settings.offset_time = 0.5;  // the static offset is opt-in (off by default)
  settings.identify_time = 0.5;
  ComplianceSupervisor supervisor(settings, 16, 1);
  const double dt = 1e-3;
  const Eigen::VectorXd q_d = Eigen::VectorXd::Zero(1);
  Eigen::VectorXd q(1);
  q(0) = 0.030;
  double t = 0.0;
  bool switched = false;
  const int window = static_cast<int>(settings.identify_time / dt);
  for (int k = 0; k < window + 1000; ++k)
    switched = supervisor.update(t += dt, dt, q, q_d) || switched;
  EXPECT_FALSE(switched);
  EXPECT_FALSE(supervisor.identifying());
  EXPECT_NEAR(supervisor.offset()(0), 0.030, 1e-4);  // e^(−window/τ) of it is left: 58 µrad
  EXPECT_LT(supervisor.deviation(), 1e-4);
  q(0) = 0.045;
  int ticks = 0;
  while (!supervisor.update(t += dt, dt, q, q_d) && ticks < 5000) ++ticks;
  EXPECT_NEAR((ticks + 1) * dt, settings.dwell_on, 1.5 * dt);
  // The later, at-rest learning stays within offset_limit of the identified offset.
  ComplianceSupervisor creep(settings, 16, 1);
  q(0) = 0.030;
  for (int k = 0; k < window + 10; ++k) creep.update(k * dt, dt, q, q_d);
  q(0) = 0.030 + 0.9 * settings.threshold;  // held at rest: learned up to the cap only
  for (int k = 0; k < 10000; ++k) creep.update((window + k) * dt, dt, q, q_d);
  EXPECT_NEAR(creep.offset()(0), 0.030 + settings.offset_limit, 1e-4);
}

}  // namespace ahqp::controller
