// FaultyRobot's per-tick calls never allocate: Eigen's allocation check is off and a global
// operator new hook counts every C++ allocation while the ticks run, with every fault kind active.
#include "fake_robot.hpp"

#include <ahqp/faults/faulty_robot.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "../common/allocation_counter.hpp"

using ahqp::test_support::allocation_counts;

namespace ahqp::faults {
namespace {

TEST(FaultsRealtime, FaultyRobotTicksNeverAllocate) {
  test::FakeRobot fake;
  FaultSchedule schedule(64, 7);
  SeededRandom random(5);
  for (int k = 0; k < 40; ++k) {
    const auto kind = static_cast<FaultKind>(k % kNumFaultKinds);
    ASSERT_EQ(schedule.add(random_fault_event(kind, 0, 1500, 7, random)),
              FaultScheduleError::kNone);
  }
  FaultyRobot robot(fake, schedule, 11);
  FaultSchedule smaller(8, 7);
  ASSERT_EQ(smaller.add(schedule.event(0)), FaultScheduleError::kNone);
  robot::RobotState state;
  state.resize(7);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(7);

  const auto before = allocation_counts();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 2000; ++k) {
    robot.read_state(state);
    tau = 0.5 * state.q;
    robot.write_torque(state.t, tau);
    if (k == 1000) robot.reset();
  }
  const int started = robot.events_started();
  robot.set_schedule(smaller);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ((allocation_counts() - before).cpp, 0);
  EXPECT_GT(started, 0);
}

}  // namespace
}  // namespace ahqp::faults
