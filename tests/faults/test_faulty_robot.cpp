// FaultyRobot against a robot whose true state is known at every tick: each fault alters exactly
// what it should, on exactly its ticks, and nothing else.
#include "fake_robot.hpp"

#include <ahqp/faults/faulty_robot.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace ahqp::faults {
namespace {

using test::FakeRobot;

FaultEvent make_event(FaultKind kind, long start_tick, int duration_ticks) {
  FaultEvent event;
  event.kind = kind;
  event.start_tick = start_tick;
  event.duration_ticks = duration_ticks;
  return event;
}

// Runs `ticks` ticks, writing torque k·1 (all entries) at tick k; calls check(k, state, fake).
template <typename Check>
void run(FaultyRobot& robot, FakeRobot& fake, long ticks, Check check) {
  robot::RobotState state;
  state.resize(robot.num_joints());
  Eigen::VectorXd tau(robot.num_joints());
  for (long k = 0; k < ticks; ++k) {
    ASSERT_EQ(robot.read_state(state), robot::RobotInterfaceStatus::kOk);
    check(k, state, fake);
    tau.setConstant(static_cast<double>(k));
    robot.write_torque(state.t, tau);
  }
}

void expect_true_state(long k, const robot::RobotState& state) {
  for (int i = 0; i < state.q.size(); ++i) {
    EXPECT_EQ(state.q[i], FakeRobot::q_at(k, i)) << "tick " << k << " joint " << i;
    EXPECT_EQ(state.dq[i], FakeRobot::dq_at(k, i)) << "tick " << k << " joint " << i;
  }
  EXPECT_EQ(state.t, static_cast<double>(k) * 1e-3);
}

TEST(FaultyRobot, EmptyScheduleIsTransparent) {
  FakeRobot fake;
  FaultyRobot robot(fake, FaultSchedule());
  run(robot, fake, 50, [](long k, const robot::RobotState& s, const FakeRobot& f) {
    expect_true_state(k, s);
    if (k > 0) {
      EXPECT_EQ(f.last_tau()[0], static_cast<double>(k - 1));
    }
  });
  EXPECT_EQ(robot.events_started(), 0);
}

TEST(FaultyRobot, NaNLandsInOneEntryOnItsTicksOnly) {
  FakeRobot fake;
  FaultSchedule schedule;
  FaultEvent nan = make_event(FaultKind::kNaN, 10, 3);
  nan.channel = MeasuredChannel::kVelocity;
  nan.joint = 4;
  ASSERT_EQ(schedule.add(nan), FaultScheduleError::kNone);
  FaultyRobot robot(fake, schedule);
  run(robot, fake, 30, [](long k, const robot::RobotState& s, const FakeRobot&) {
    const bool on = k >= 10 && k < 13;
    for (int i = 0; i < 7; ++i) {
      EXPECT_EQ(s.q[i], FakeRobot::q_at(k, i));
      if (on && i == 4) {
        EXPECT_TRUE(std::isnan(s.dq[i])) << "tick " << k;
      } else {
        EXPECT_EQ(s.dq[i], FakeRobot::dq_at(k, i)) << "tick " << k << " joint " << i;
      }
    }
  });
  EXPECT_EQ(robot.events_started(), 1);
  EXPECT_EQ(robot.faulty_ticks(FaultKind::kNaN), 3);
}

TEST(FaultyRobot, InfCarriesTheEventsSign) {
  for (const double sign : {1.0, -1.0}) {
    FakeRobot fake;
    FaultSchedule schedule;
    FaultEvent inf;
    inf.kind = FaultKind::kInf;
    inf.start_tick = 5;
    inf.channel = MeasuredChannel::kPosition;
    inf.joint = 0;
    inf.value = sign;
    ASSERT_EQ(schedule.add(inf), FaultScheduleError::kNone);
    FaultyRobot robot(fake, schedule);
    run(robot, fake, 10, [sign](long k, const robot::RobotState& s, const FakeRobot&) {
      if (k == 5) {
        EXPECT_TRUE(std::isinf(s.q[0]));
        EXPECT_EQ(std::signbit(s.q[0]), sign < 0);
      } else {
        EXPECT_EQ(s.q[0], FakeRobot::q_at(k, 0));
      }
      for (int i = 1; i < 7; ++i) EXPECT_EQ(s.q[i], FakeRobot::q_at(k, i));
    });
  }
}

TEST(FaultyRobot, StaleRepeatsTheLastStateThenResumes) {
  for (const int length : {1, 7, kMaxStaleTicks}) {
    FakeRobot fake;
    FaultSchedule schedule;
    FaultEvent stale = make_event(FaultKind::kStale, 20, length);
    ASSERT_EQ(schedule.add(stale), FaultScheduleError::kNone);
    FaultyRobot robot(fake, schedule);
    run(robot, fake, 60, [length](long k, const robot::RobotState& s, const FakeRobot&) {
      const bool on = k >= 20 && k < 20 + length;
      expect_true_state(on ? 19 : k, s);
    });
    EXPECT_EQ(robot.faulty_ticks(FaultKind::kStale), length);
  }
}

TEST(FaultyRobot, StaleLongerThanTwentyTicksIsRefused) {
  FaultSchedule schedule;
  FaultEvent stale;
  stale.kind = FaultKind::kStale;
  stale.duration_ticks = kMaxStaleTicks + 1;
  EXPECT_EQ(schedule.add(stale), FaultScheduleError::kBadEvent);
  EXPECT_EQ(schedule.size(), 0);
}

TEST(FaultyRobot, ScheduleChecksEventsAndCapacity) {
  FaultSchedule schedule(2, 7);
  FaultEvent event;
  event.kind = FaultKind::kNaN;
  event.joint = 7;
  EXPECT_EQ(schedule.add(event), FaultScheduleError::kBadEvent);
  event.joint = 6;
  event.duration_ticks = 0;
  EXPECT_EQ(schedule.add(event), FaultScheduleError::kBadEvent);
  event.duration_ticks = 1;
  event.start_tick = -1;
  EXPECT_EQ(schedule.add(event), FaultScheduleError::kBadEvent);
  event.start_tick = 0;
  EXPECT_EQ(schedule.add(event), FaultScheduleError::kNone);
  EXPECT_EQ(schedule.add(event), FaultScheduleError::kNone);
  EXPECT_EQ(schedule.add(event), FaultScheduleError::kCapacityExceeded);
  EXPECT_EQ(schedule.size(), 2);
}

TEST(FaultyRobot, NoiseHasTheRequestedStandardDeviation) {
  FakeRobot fake;
  FaultSchedule schedule;
  FaultEvent noise = make_event(FaultKind::kNoise, 0, 20000);
  noise.value = 1e-3;
  noise.velocity_noise_ratio = 10.0;
  ASSERT_EQ(schedule.add(noise), FaultScheduleError::kNone);
  FaultyRobot robot(fake, schedule, 42);
  double sum_q = 0.0, sum_q2 = 0.0, sum_dq2 = 0.0, sum_cross = 0.0;
  long count = 0;
  run(robot, fake, 20000, [&](long k, const robot::RobotState& s, const FakeRobot&) {
    for (int i = 0; i < 7; ++i) {
      const double e = s.q[i] - FakeRobot::q_at(k, i);
      const double e_dq = s.dq[i] - FakeRobot::dq_at(k, i);
      sum_q += e;
      sum_q2 += e * e;
      sum_dq2 += e_dq * e_dq;
      sum_cross += e * e_dq;
      ++count;
    }
  });
  const double n = static_cast<double>(count);
  // 140 000 samples: the sample standard deviation is within 1 % of σ with overwhelming
  // probability (its relative standard error is 1/sqrt(2N) ≈ 0.2 %), the mean within 5σ/sqrt(N).
  EXPECT_NEAR(std::sqrt(sum_q2 / n), 1e-3, 1e-5);
  EXPECT_NEAR(std::sqrt(sum_dq2 / n), 1e-2, 1e-4);
  EXPECT_LT(std::abs(sum_q / n), 5.0 * 1e-3 / std::sqrt(n));
  // Position and velocity noise are independent draws.
  EXPECT_LT(std::abs(sum_cross / n) / (1e-3 * 1e-2), 0.02);
}

TEST(FaultyRobot, NoiseIsFixedBySeedAndResetReplaysIt) {
  FaultSchedule schedule;
  FaultEvent noise;
  noise.kind = FaultKind::kNoise;
  noise.duration_ticks = 100;
  noise.value = 1e-3;
  ASSERT_EQ(schedule.add(noise), FaultScheduleError::kNone);
  auto record = [&](std::uint64_t seed, bool reset_midway) {
    FakeRobot fake;
    FaultyRobot robot(fake, schedule, seed);
    std::vector<double> values;
    robot::RobotState state;
    state.resize(7);
    for (int pass = 0; pass < (reset_midway ? 2 : 1); ++pass) {
      if (pass == 1) robot.reset();
      values.clear();
      for (int k = 0; k < 100; ++k) {
        robot.read_state(state);
        // Only the noise itself: the fake's state advances regardless of reset().
        values.push_back(state.q[3] - FakeRobot::q_at(fake.tick(), 3));
        robot.write_torque(state.t, Eigen::VectorXd::Zero(7));
      }
    }
    return values;
  };
  EXPECT_EQ(record(7, false), record(7, false));
  // After reset() the noise replays; the fake's q differs, so (q + e) − q rounds differently.
  const std::vector<double> first = record(7, false), replayed = record(7, true);
  ASSERT_EQ(first.size(), replayed.size());
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_NEAR(first[k], replayed[k], 1e-15);
  EXPECT_NE(record(7, false), record(8, false));
}

TEST(FaultyRobot, DroppedCommandRepeatsTheLastForwardedTorque) {
  FakeRobot fake;
  FaultSchedule schedule;
  FaultEvent drop = make_event(FaultKind::kDroppedCommand, 10, 4);
  ASSERT_EQ(schedule.add(drop), FaultScheduleError::kNone);
  FaultyRobot robot(fake, schedule);
  // check() sees the fake after write_torque of tick k−1: it holds k−1, or 9 while dropped.
  run(robot, fake, 20, [](long k, const robot::RobotState&, const FakeRobot& f) {
    if (k == 0) return;
    const long written = k - 1;
    const double expected = (written >= 10 && written < 14) ? 9.0 : static_cast<double>(written);
    EXPECT_EQ(f.last_tau()[0], expected) << "tick " << k;
    EXPECT_EQ(f.tick(), k) << "the robot still advances on a dropped packet";
  });
  EXPECT_EQ(robot.faulty_ticks(FaultKind::kDroppedCommand), 4);
}

TEST(FaultyRobot, FaultsCombineOnOneTick) {
  FakeRobot fake;
  FaultSchedule schedule;
  FaultEvent stale = make_event(FaultKind::kStale, 5, 5);
  FaultEvent nan;
  nan.kind = FaultKind::kNaN;
  nan.start_tick = 7;
  nan.joint = 2;
  ASSERT_EQ(schedule.add(stale), FaultScheduleError::kNone);
  ASSERT_EQ(schedule.add(nan), FaultScheduleError::kNone);
  FaultyRobot robot(fake, schedule);
  run(robot, fake, 12, [](long k, const robot::RobotState& s, const FakeRobot&) {
    if (k == 7) {
      EXPECT_TRUE(std::isnan(s.q[2]));
      EXPECT_EQ(s.q[1], FakeRobot::q_at(4, 1));
    }
    // After both events the state is the true one again: the NaN never entered the hold.
    if (k >= 10) expect_true_state(k, s);
  });
  EXPECT_EQ(robot.events_started(), 2);
}

TEST(FaultyRobot, RandomEventsAreValidAndFixedBySeed) {
  for (int kind = 0; kind < kNumFaultKinds; ++kind) {
    SeededRandom a(99), b(99);
    FaultSchedule schedule(1000, 7);
    for (int k = 0; k < 200; ++k) {
      const FaultEvent e = random_fault_event(static_cast<FaultKind>(kind), 100, 900, 7, a);
      const FaultEvent f = random_fault_event(static_cast<FaultKind>(kind), 100, 900, 7, b);
      EXPECT_EQ(e.start_tick, f.start_tick);
      EXPECT_EQ(e.duration_ticks, f.duration_ticks);
      EXPECT_EQ(e.joint, f.joint);
      EXPECT_GE(e.start_tick, 100);
      EXPECT_LE(e.start_tick, 900);
      EXPECT_EQ(schedule.add(e), FaultScheduleError::kNone);
    }
  }
}

TEST(SeededRandom, UniformAndNormalMoments) {
  SeededRandom random(3);
  const int n = 200000;
  double sum_u = 0.0, sum_z = 0.0, sum_z2 = 0.0;
  for (int k = 0; k < n; ++k) {
    const double u = random.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum_u += u;
    const double z = random.normal();
    ASSERT_TRUE(std::isfinite(z));
    sum_z += z;
    sum_z2 += z * z;
  }
  // Uniform mean 1/2 (σ = 1/sqrt(12 n)), normal mean 0 and variance 1 (σ ≈ sqrt(2/n)), 5σ bands.
  EXPECT_NEAR(sum_u / n, 0.5, 5.0 / std::sqrt(12.0 * n));
  EXPECT_NEAR(sum_z / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sum_z2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
}

}  // namespace
}  // namespace ahqp::faults
