// The libfranka torque callback without a robot: a MuJoCo plant stands in for the Panda (it gets
// the command plus g(q), as the robot adds gravity), and each command is checked against what
// docs/franka.md promises: finite, rate-limited against tau_J_d (so the first one starts from
// zero), τ − g(q) of our model when the limit is not active, no allocation, and the stops.
#include "callback_rig.hpp"

#include <ahqp/controller/control_loop.hpp>
#include <array>

#include <franka/rate_limiting.h>
#include <gtest/gtest.h>

#include <ahqp/analysis/limit_checker.hpp>
#include <ahqp/analysis/run_log.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "../common/allocation_counter.hpp"

namespace ahqp::franka {
namespace {

using test_support::allocation_counts;
using testing_support::Rig;

bool finite(const std::array<double, 7>& a) {
  for (double v : a)
    if (!std::isfinite(v)) return false;
  return true;
}

// Tick k of a motion that started at k = 0, its allocations added to `allocations`.
::franka::Torques counted_call(Rig& rig, int k, long& allocations) {
  const auto before = allocation_counts();
  Eigen::internal::set_is_malloc_allowed(false);
  const ::franka::Torques out = (*rig.callback)(rig.state, ::franka::Duration(k == 0 ? 0 : 1));
  Eigen::internal::set_is_malloc_allowed(true);
  const auto used = allocation_counts() - before;
  allocations += used.cpp + used.c;
  return out;
}

TEST(TorqueCallback, CommandsAreRateLimitedGravityFreeAndAllocationFree) {
  Rig rig;
  robot::RobotData g_data(rig.model);
  long limited = 0, free_ticks = 0;
  long allocations = 0;
  for (int k = 0; k < 3000; ++k) {
    rig.measure();
    const std::array<double, 7> tau_last = rig.state.tau_J_d;
    const ::franka::Torques out = counted_call(rig, k, allocations);
    ASSERT_TRUE(finite(out.tau_J)) << "tick " << k;
    ASSERT_FALSE(out.motion_finished) << "tick " << k;
    // libfranka's limit: at most kMaxTorqueRate · 1 ms from the last desired torque (zero at
    // the first command).
    double step = 0.0;
    for (std::size_t i = 0; i < 7; ++i) step = std::max(step, std::abs(out.tau_J[i] - tau_last[i]));
    ASSERT_LE(step, 1.0 + 1e-9) << "tick " << k;
    if (step > 0.999) {
      ++limited;
    } else {
      // Not limited: exactly the controller's τ minus g(q) of our model, computed here anew.
      Eigen::VectorXd q(7);
      for (int i = 0; i < 7; ++i) q(i) = rig.state.q[static_cast<std::size_t>(i)];
      robot::update(rig.model, g_data, q, Eigen::VectorXd::Zero(7));
      const Eigen::VectorXd expected = rig.controller->data().tau - robot::gravity(g_data);
      for (int i = 0; i < 7; ++i) {
        ASSERT_NEAR(out.tau_J[static_cast<std::size_t>(i)], expected(i), 1e-9) << "tick " << k;
      }
      ++free_ticks;
    }
    rig.apply(out);
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(free_ticks, 2900);
  EXPECT_EQ(rig.callback->logged(), 3000);
  rig.callback->finish();  // the writer thread's rows
  EXPECT_EQ(rig.result.ticks_run, 3000);
  EXPECT_TRUE(rig.callback->failure().empty());
  // The reach moved the tool towards the person's position (the controller really ran).
  const Eigen::Vector3d p = rig.result.tool_position.back();
  EXPECT_LT((p - rig.scenario.initial_target->position).norm(),
            (rig.result.tool_position.front() - rig.scenario.initial_target->position).norm());
}

TEST(TorqueCallback, NonFiniteStateEndsTheMotionWithAFiniteLimitedTorque) {
  Rig rig;
  for (int k = 0; k < 1001; ++k) {
    rig.measure();
    if (k == 1000) rig.state.q[3] = std::numeric_limits<double>::quiet_NaN();
    const std::array<double, 7> tau_last = rig.state.tau_J_d;
    const ::franka::Torques out = (*rig.callback)(rig.state, ::franka::Duration(k == 0 ? 0 : 1));
    ASSERT_TRUE(finite(out.tau_J));
    if (k < 1000) {
      ASSERT_FALSE(out.motion_finished);
      rig.apply(out);
      continue;
    }
    EXPECT_TRUE(out.motion_finished);
    for (std::size_t i = 0; i < 7; ++i) EXPECT_LE(std::abs(out.tau_J[i] - tau_last[i]), 1.0 + 1e-9);
  }
  EXPECT_EQ(rig.callback->failure(), "non-finite robot state at t = 1.000 s; stopped");
}

TEST(TorqueCallback, ControllerFaultStopsWithDampingThenFinishes) {
  Rig rig;
  bool finished = false;
  long stop_calls = 0;
  std::array<double, 7> frozen_q{}, frozen_dq{};
  for (int k = 0; k < 2000 && !finished; ++k) {
    rig.measure();
    // From 0.5 s on the sensor freezes: the same reading while joint 1 moves. Beyond the bridged
    // ticks the controller latches its safe state (a reading outside the range would only brake).
    if (k == 500) {
      frozen_q = rig.state.q;
      frozen_dq = rig.state.dq;
      frozen_dq[0] = 0.2;
    }
    if (k >= 500) {
      rig.state.q = frozen_q;
      rig.state.dq = frozen_dq;
    }
    const ::franka::Torques out = (*rig.callback)(rig.state, ::franka::Duration(k == 0 ? 0 : 1));
    ASSERT_TRUE(finite(out.tau_J));
    if (k >= 500) ++stop_calls;
    if (rig.callback->stopping() && !out.motion_finished) {
      // The stop's command: -K_qd q̇, rate-limited against the last one.
      for (std::size_t i = 0; i < 7; ++i) {
        const double target =
            -rig.controller->settings().K_qd(static_cast<Eigen::Index>(i)) * rig.state.dq[i];
        const double last = rig.state.tau_J_d[i];
        const double expected = std::clamp(target, last - ::franka::kMaxTorqueRate[i] * 1e-3,
                                           last + ::franka::kMaxTorqueRate[i] * 1e-3);
        ASSERT_NEAR(out.tau_J[i], expected, 1e-9);
      }
    }
    finished = out.motion_finished;
    rig.apply(out);
  }
  EXPECT_TRUE(finished);
  // The fault after at most max_bridged_ticks + 2 frozen readings, then the stop's 0.5 s at most.
  const int bridged = rig.controller->settings().max_bridged_ticks;
  EXPECT_LE(stop_calls, bridged + 2 + 501);
  EXPECT_EQ(rig.callback->failure().rfind("controller_fault at t = 0.5", 0), 0u)
      << rig.callback->failure();
  EXPECT_NE(rig.callback->failure().find("; stopped"), std::string::npos);
}

// libfranka's control() low-pass (the default 100 Hz): each command is the first-order filter
// y = y_last + a (x - y_last), a = dt / (dt + 1 / (2 pi f)), of τ − g(q) against tau_J_d, then
// the rate limit; recomputed here from the formula of Robot::control's documentation.
TEST(TorqueCallback, LowPassFiltersTheCommandAgainstTauJd) {
  const double f = 100.0, dt = 1e-3;
  Rig rig(-1.0, f);
  const double a = dt / (dt + 1.0 / (2.0 * M_PI * f));
  robot::RobotData g_data(rig.model);
  long filtered = 0;
  double largest_filter_effect = 0.0;
  for (int k = 0; k < 1500; ++k) {
    rig.measure();
    const std::array<double, 7> tau_last = rig.state.tau_J_d;
    const ::franka::Torques out = (*rig.callback)(rig.state, ::franka::Duration(k == 0 ? 0 : 1));
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q(i) = rig.state.q[static_cast<std::size_t>(i)];
    robot::update(rig.model, g_data, q, Eigen::VectorXd::Zero(7));
    const Eigen::VectorXd x = rig.controller->data().tau - robot::gravity(g_data);
    double step = 0.0;
    for (std::size_t i = 0; i < 7; ++i) step = std::max(step, std::abs(out.tau_J[i] - tau_last[i]));
    ASSERT_LE(step, 1.0 + 1e-9) << "tick " << k;
    if (step < 0.999) {
      for (int i = 0; i < 7; ++i) {
        const auto j = static_cast<std::size_t>(i);
        const double expected = tau_last[j] + a * (x(i) - tau_last[j]);
        ASSERT_NEAR(out.tau_J[j], expected, 1e-9) << "tick " << k << " joint " << i;
        largest_filter_effect = std::max(largest_filter_effect, std::abs(x(i) - out.tau_J[j]));
      }
      ++filtered;
    }
    rig.apply(out);
  }
  EXPECT_GT(filtered, 1400);
  // The filter did act (the command is not τ − g itself).
  EXPECT_GT(largest_filter_effect, 1e-3);
}

// A payload grasp: the call at its tick ends the motion without a step (setLoad is refused
// during a motion); after load_told() the next motion goes on on the robot's clock (the ticks of
// the gap are logged as no_step) and subtracts the gravity of the load the robot now adds.
TEST(TorqueCallback, PayloadGraspEndsTheMotionAndResumesWithTheLoad) {
  Rig rig(0.2);
  scenario::GraspEvent grasp;
  grasp.t = 0.05;
  grasp.object = "item";
  grasp.attach = true;
  grasp.payload = true;
  rig.scenario.grasps.push_back(grasp);
  robot::Payload load;
  load.mass = 1.5;
  load.com = Eigen::Vector3d(0.0, 0.0, 0.1);
  robot::RobotData g_data(rig.model);
  g_data.set_payload(load);
  long time_ms = 100;  // the robot's clock (RobotState::time) at the first call
  bool resumed = false;
  int checked = 0;
  for (int call = 0; call < 200; ++call) {
    rig.measure();
    rig.state.time = ::franka::Duration(static_cast<std::uint64_t>(time_ms));
    const bool first_of_motion = call == 0 || resumed;
    const auto before = allocation_counts();
    Eigen::internal::set_is_malloc_allowed(false);
    const ::franka::Torques out =
        (*rig.callback)(rig.state, ::franka::Duration(first_of_motion ? 0 : 1));
    Eigen::internal::set_is_malloc_allowed(true);
    const auto used = allocation_counts() - before;
    // No call allocates: the grasp's pause and the resumed call that fills the gap's rows too.
    EXPECT_EQ(used.cpp + used.c, 0) << "call " << call;
    resumed = false;
    ASSERT_TRUE(finite(out.tau_J));
    if (time_ms - 100 == 50) {
      // The grasp's tick: no step, the last desired torque held, the motion finished.
      EXPECT_TRUE(out.motion_finished);
      EXPECT_EQ(rig.callback->pending_grasp(), 0);
      for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(out.tau_J[i], rig.state.tau_J_d[i]);
      EXPECT_EQ(rig.callback->logged(), 50);
      rig.apply(out);
      rig.callback->load_told(load);
      EXPECT_EQ(rig.callback->pending_grasp(), -1);
      // The robot holds for 5 ms (setLoad, the next Move); the plant runs on under the hold.
      for (int gap = 0; gap < 5; ++gap) rig.apply(::franka::Torques(rig.state.tau_J_d));
      time_ms += 6;
      rig.state.tau_J_d = {};  // a new motion starts from zero torque
      resumed = true;
      continue;
    }
    ASSERT_FALSE(out.motion_finished && time_ms - 100 < 199) << "at " << time_ms;
    if (time_ms - 100 > 56) {
      // After the grasp: τ − g(q) with the load (where the rate limit does not act).
      Eigen::VectorXd q(7);
      for (int i = 0; i < 7; ++i) q(i) = rig.state.q[static_cast<std::size_t>(i)];
      robot::update(rig.model, g_data, q, Eigen::VectorXd::Zero(7));
      const Eigen::VectorXd expected = rig.controller->data().tau - robot::gravity(g_data);
      double step = 0.0;
      for (std::size_t i = 0; i < 7; ++i)
        step = std::max(step, std::abs(out.tau_J[i] - rig.state.tau_J_d[i]));
      if (step < 0.999) {
        for (int i = 0; i < 7; ++i)
          EXPECT_NEAR(out.tau_J[static_cast<std::size_t>(i)], expected(i), 1e-9);
        ++checked;
      }
    }
    rig.apply(out);
    if (out.motion_finished) break;
    ++time_ms;
  }
  EXPECT_GT(checked, 100);
  // One log row per tick of the robot's clock, the gap's six without a step.
  ASSERT_EQ(rig.callback->logged(), 200);
  rig.callback->finish();
  ASSERT_EQ(rig.result.log.samples.size(), 200u);
  int no_step = 0;
  for (long k = 0; k < 200; ++k) {
    const auto& row = rig.result.log.samples[static_cast<std::size_t>(k)];
    EXPECT_NEAR(row.t, static_cast<double>(k) * 1e-3, 1e-12);
    if (row.status == "no_step") ++no_step;
  }
  EXPECT_EQ(no_step, 6);
  EXPECT_TRUE(rig.callback->failure().empty());
}

TEST(TorqueCallback, TheLogIsStreamedWithBoundedMemory) {
  // A 120 s scenario: the callback used to size 120000 rows at setup (about 2.5 GB for the
  // documented 3600 s). Now the rows go through a fixed ring to a writer thread that streams
  // log.csv and keeps every log_stride-th row (at most max_kept_rows).
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("ahqp_callback_log_" + std::to_string(getpid()));
  fs::create_directories(dir);
  FrankaRunOptions options;
  options.cutoff_frequency = 1000.0;
  options.log_file = dir / "log.csv";
  options.max_kept_rows = 1000;
  options.log_buffer_rows = 4096;
  Rig rig(120.0);
  rig.callback.reset();
  rig.result = scenario::RunResult{};
  rig.callback.emplace(rig.scenario, rig.model, *rig.controller, rig.target, options, rig.result);
  EXPECT_LE(rig.result.log.samples.capacity(), 1000u);
  EXPECT_LE(rig.result.tool_position.capacity(), 1000u);
  EXPECT_LE(rig.result.tau_dev.capacity(), 1000u);
  EXPECT_EQ(rig.result.log_stride, 120);
  long allocations = 0;
  constexpr int kTicks = 2400;
  for (int k = 0; k < kTicks; ++k) {
    rig.measure();
    const ::franka::Torques out = counted_call(rig, k, allocations);
    rig.apply(out);
  }
  EXPECT_EQ(allocations, 0);
  rig.callback->finish();
  EXPECT_TRUE(rig.result.log_error.empty()) << rig.result.log_error;
  EXPECT_EQ(rig.result.ticks_run, kTicks);
  // The file holds every tick on the 1 ms time base; the kept rows are its every 120th.
  const analysis::RunLog file = analysis::read_run_log(options.log_file);
  ASSERT_EQ(file.samples.size(), static_cast<std::size_t>(kTicks));
  EXPECT_NEAR(analysis::check_time_column(file, options.log_file, 1e-3), 1e-3, 1e-12);
  ASSERT_EQ(rig.result.log.samples.size(), static_cast<std::size_t>(kTicks / 120));
  ASSERT_EQ(rig.result.tool_position.size(), rig.result.log.samples.size());
  for (std::size_t i = 0; i < rig.result.log.samples.size(); ++i) {
    const analysis::RunLogSample& kept = rig.result.log.samples[i];
    const analysis::RunLogSample& row = file.samples[i * 120];
    EXPECT_NEAR(kept.t, row.t, 1e-12);
    EXPECT_LE((kept.q - row.q).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + row.q.norm()));
  }
  // The limit check and the recovery figures cover every tick, not the kept rows only.
  ASSERT_TRUE(rig.result.limit_report.has_value());
  EXPECT_EQ(rig.result.limit_report->ticks, kTicks);
  const analysis::LimitCheckReport whole = analysis::check_limits(file, rig.model.limits());
  EXPECT_EQ(rig.result.limit_report->violation_count, whole.violation_count);
  EXPECT_EQ(rig.result.limit_report->tau_saturated_ticks, whole.tau_saturated_ticks);
  ASSERT_TRUE(rig.result.recovery_report.has_value());
  fs::remove_all(dir);
}

TEST(TorqueCallback, AWriterThatFallsBehindLosesRowsAndSaysSoButNeverBlocksTheCallback) {
  // log.csv is a pipe nobody reads: once its buffer (64 KiB, about 100 rows) is full the writer
  // thread blocks in the write, the 16-row ring fills, and the callback must go on without it.
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("ahqp_callback_fifo_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path fifo = dir / "log.csv";
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const int reader =
      open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // so that the writer's open returns
  ASSERT_GE(reader, 0);
  std::signal(SIGPIPE, SIG_IGN);
  FrankaRunOptions options;
  options.cutoff_frequency = 1000.0;
  options.log_file = fifo;
  options.log_buffer_rows = 16;
  Rig rig(2.0);
  rig.callback.reset();
  rig.result = scenario::RunResult{};
  rig.callback.emplace(rig.scenario, rig.model, *rig.controller, rig.target, options, rig.result);
  long allocations = 0;
  for (int k = 0; k < 2000; ++k) {
    rig.measure();
    const ::franka::Torques out = counted_call(rig, k, allocations);
    ASSERT_TRUE(finite(out.tau_J)) << "tick " << k;
    rig.apply(out);
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(rig.callback->logged(), 2000);  // every tick handed over (or counted as lost)
  close(reader);  // the blocked write fails (EPIPE), the writer thread ends
  rig.callback->finish();
  EXPECT_NE(rig.result.log_error.find("log row(s) lost: the log writer fell behind the 16-row"),
            std::string::npos)
      << rig.result.log_error;
  EXPECT_LT(rig.result.ticks_run, 2000);
  fs::remove_all(dir);
}

TEST(TorqueCallback, EndsAtTheScenarioDuration) {
  Rig rig(0.05);
  for (int k = 0; k < 50; ++k) {
    rig.measure();
    const ::franka::Torques out = (*rig.callback)(rig.state, ::franka::Duration(k == 0 ? 0 : 1));
    EXPECT_EQ(out.motion_finished, k == 49) << "tick " << k;
    rig.apply(out);
  }
  EXPECT_TRUE(rig.callback->failure().empty());
}

// ControlLoop's status policy against a robot that fails on request.
class ScriptedRobot final : public robot::RobotInterface {
 public:
  explicit ScriptedRobot(const robot::RobotModel& model) : names_(model.joint_names()) {
    state_.resize(7);
    state_.q = model.home();
  }
  int num_joints() const override { return 7; }
  const std::vector<std::string>& joint_names() const override { return names_; }
  double period() const override { return 1e-3; }
  robot::RobotInterfaceStatus read_state(robot::RobotState& s) override {
    if (fail_read) return robot::RobotInterfaceStatus::kDeviceFault;
    s.q = state_.q;
    s.dq = state_.dq;
    return robot::RobotInterfaceStatus::kOk;
  }
  robot::RobotInterfaceStatus write_torque(double,
                                           const Eigen::Ref<const Eigen::VectorXd>&) override {
    ++writes;
    return fail_write ? robot::RobotInterfaceStatus::kDeviceFault
                      : robot::RobotInterfaceStatus::kOk;
  }
  robot::RobotState state_;
  bool fail_read = false, fail_write = false;
  int writes = 0;

 private:
  std::vector<std::string> names_;
};

struct CountingObserver final : controller::StepObserver {
  void on_step(const controller::StepRecord& r) override {
    ++calls;
    last = r.status;
    had_data = r.data != nullptr;
  }
  int calls = 0;
  controller::StepStatus last = controller::StepStatus::kOk;
  bool had_data = false;
};

TEST(ControlLoop, OneStatusPolicy) {
  Rig rig;
  ScriptedRobot robot(rig.model);
  CountingObserver observer;
  controller::ControlLoop loop(*rig.controller, robot, &observer);
  ASSERT_EQ(loop.reset(), controller::StepStatus::kOk);
  EXPECT_EQ(loop.run(5), controller::StepStatus::kOk);
  EXPECT_EQ(robot.writes, 5);
  EXPECT_EQ(observer.calls, 5);
  EXPECT_TRUE(observer.had_data);

  // A non-finite reading is the controller's to handle (it ticks on it, and its torque is
  // finite); the step says so.
  robot.state_.dq(2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(loop.step(), controller::StepStatus::kBadState);
  EXPECT_EQ(robot.writes, 6);
  EXPECT_TRUE(observer.had_data);
  EXPECT_TRUE(rig.controller->data().tau.allFinite());
  robot.state_.dq(2) = 0.0;
  ASSERT_EQ(loop.reset(), controller::StepStatus::kOk);  // clears what the reading latched
  EXPECT_EQ(loop.step(), controller::StepStatus::kOk);   // on reset()'s reading: no new read
  EXPECT_EQ(robot.writes, 7);

  robot.fail_read = true;
  EXPECT_EQ(loop.run(10), controller::StepStatus::kReadFailed);  // stops at the first
  EXPECT_EQ(observer.calls, 8);
  robot.fail_read = false;

  robot.fail_write = true;
  EXPECT_EQ(loop.step(), controller::StepStatus::kWriteFailed);
  robot.fail_write = false;

  // Outside joint 1's range is not a fault: the controller brakes from the fresh reading.
  robot.state_.q(0) = 3.0;
  EXPECT_EQ(loop.step(), controller::StepStatus::kOk);
  EXPECT_EQ(rig.controller->data().status, controller::TickStatus::kBraking);
  EXPECT_EQ(robot.writes, 9);
  // A frozen sensor (the same reading while moving, beyond the bridged ticks) latches the safe
  // state; its torque is still written.
  robot.state_.q(0) = rig.model.home()(0);
  robot.state_.dq(0) = 0.2;
  controller::StepStatus status = controller::StepStatus::kOk;
  int steps = 0;
  while (status == controller::StepStatus::kOk && steps < 100) {
    status = loop.step();
    ++steps;
  }
  const int bridged = rig.controller->settings().max_bridged_ticks;
  EXPECT_EQ(status, controller::StepStatus::kControllerFault);
  EXPECT_GT(steps, bridged);
  EXPECT_LE(steps, bridged + 2);
  EXPECT_EQ(robot.writes, 9 + steps);
}

}  // namespace
}  // namespace ahqp::franka
