// The supervisor's threshold, hysteresis and dwell logic on synthetic e_q signals.
#include <ahqp/controller/compliance_supervisor.hpp>

#include <gtest/gtest.h>

namespace ahqp::controller {
namespace {

TEST(ComplianceSupervisor, ShortExcursionAboveThresholdDoesNotSwitch) {
  SupervisorSettings settings;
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
}  // namespace ahqp::controller
