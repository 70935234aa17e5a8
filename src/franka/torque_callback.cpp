#include "torque_callback.hpp"
#include <ahqp/analysis/limit_checker.hpp>
#include <ahqp/analysis/recovery.hpp>
#include <ahqp/analysis/run_log.hpp>
#include <ahqp/controller/control_loop.hpp>
#include <ahqp/scenario/scenario_metrics.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <franka/lowpass_filter.h>
#include <franka/rate_limiting.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <thread>
#include <vector>

namespace ahqp::franka {
namespace {

using Array7 = std::array<double, 7>;
constexpr double kDt = 1e-3;
// The controller's model moves to a grasp's payload over this time (s): the in-process runner's
// ramp (scenario_runner.cpp), so that both runs see the same controller.
constexpr double kPayloadRampTime = 0.2;

// The robot seen by ControlLoop: read_state() hands over the state libfranka gave the callback,
// write_torque() keeps the controller's torque for the callback to send.
class CallbackRobot final : public robot::RobotInterface {
 public:
  explicit CallbackRobot(std::vector<std::string> names) : names_(std::move(names)) {
    state_.resize(7);
    tau_.setZero(7);
  }
  int num_joints() const override { return 7; }
  const std::vector<std::string>& joint_names() const override { return names_; }
  double period() const override { return kDt; }
  robot::RobotInterfaceStatus read_state(robot::RobotState& state) override {
    if (state.q.size() != 7 || state.dq.size() != 7) {
      return robot::RobotInterfaceStatus::kSizeMismatch;
    }
    state.t = state_.t;
    state.q = state_.q;
    state.dq = state_.dq;
    return robot::RobotInterfaceStatus::kOk;
  }
  robot::RobotInterfaceStatus write_torque(double,
                                           const Eigen::Ref<const Eigen::VectorXd>& tau) override {
    if (tau.size() != 7 || !tau.allFinite()) return robot::RobotInterfaceStatus::kRejectedCommand;
    tau_ = tau;
    return robot::RobotInterfaceStatus::kOk;
  }
  void set(double t, const ::franka::RobotState& s) {
    state_.t = t;
    for (int i = 0; i < 7; ++i) {
      const auto k = static_cast<std::size_t>(i);
      state_.q(i) = s.q[k];
      state_.dq(i) = s.dq[k];
    }
    // The robot's estimate of the external force at the end effector (W, N): the log's f_h.
    for (int i = 0; i < 3; ++i) f_ext_(i) = s.O_F_ext_hat_K[static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd& tau() const { return tau_; }
  const Eigen::Vector3d& f_ext() const { return f_ext_; }

 private:
  std::vector<std::string> names_;
  robot::RobotState state_;
  Eigen::VectorXd tau_;
  Eigen::Vector3d f_ext_ = Eigen::Vector3d::Zero();
};

// One log row as the callback hands it over: the row, and the tool position and the torque
// beyond gravity (RunResult::tool_position, tau_dev) computed with it.
struct LogRow {
  analysis::RunLogSample sample;
  Eigen::Vector3d tool = Eigen::Vector3d::Zero();
  double tau_dev = 0.0;
};

// A single-producer single-consumer ring of log rows, every slot sized at setup: the callback
// claims a slot, fills it and publishes it (no allocation, no lock: two atomic counters); the
// writer thread reads the oldest published slot and pops it. A full ring refuses a claim.
class RowRing {
 public:
  RowRing(std::size_t capacity, const LogRow& blank)
      : rows_(std::max<std::size_t>(2, capacity), blank) {}
  LogRow* claim() {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= rows_.size()) return nullptr;
    return &rows_[head % rows_.size()];
  }
  void publish() {
    head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }
  const LogRow* front() const {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return nullptr;
    return &rows_[tail % rows_.size()];
  }
  void pop() { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

 private:
  std::vector<LogRow> rows_;
  std::atomic<std::size_t> head_{0}, tail_{0};
};

// The writer thread's side: takes the rows off the ring into log.csv (when streamed), the limit
// check and the recovery figures (every row), and keeps every stride-th row in `result`. Not
// real-time: it may block on the disk; the callback never waits for it.
class LogDrain {
 public:
  LogDrain(RowRing& ring, scenario::RunResult& result, const scenario::Scenario& scenario,
           const robot::RobotModel& model, const FrankaRunOptions& options, long ticks,
           const analysis::RunLogSample& blank)
      : ring_(ring),
        result_(result),
        checker_(model.limits(), 7),
        recovery_(model.limits(), 7, scenario::recovery_settings(scenario)) {
    if (!options.log_file.empty()) {
      writer_.emplace(options.log_file, 7);  // throws RunLogError naming the file
      result.log_file = options.log_file;
    }
    const long most = std::max(1L, options.max_kept_rows);
    stride_ = (ticks + most - 1) / most;
    result.log_stride = stride_;
    const auto kept = static_cast<std::size_t>((ticks + stride_ - 1) / stride_);
    result.log.samples.assign(kept, blank);
    result.tool_position.reserve(kept);
    result.tau_dev.reserve(kept);
    thread_ = std::thread([this] { run(); });
  }
  ~LogDrain() { finish(); }
  LogDrain(const LogDrain&) = delete;
  LogDrain& operator=(const LogDrain&) = delete;

  // Joins the thread (after it took every published row) and fills the result.
  void finish() {
    if (finished_) return;
    finished_ = true;
    stop_.store(true, std::memory_order_release);
    if (thread_.joinable()) thread_.join();
    drain();
    const auto kept = static_cast<std::size_t>((rows_ + stride_ - 1) / stride_);
    if (kept < result_.log.samples.size()) result_.log.samples.resize(kept);
    scenario::finish_run(result_, rows_, checker_, recovery_, writer_);
  }
  long rows() const { return rows_; }

 private:
  void run() {
    while (!stop_.load(std::memory_order_acquire)) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  void drain() {
    for (const LogRow* row = ring_.front(); row != nullptr; row = ring_.front()) {
      take(*row);
      ring_.pop();
    }
  }
  void take(const LogRow& row) {
    if (writer_) writer_->write(row.sample);
    checker_.add(row.sample);
    recovery_.add(row.sample);
    if (rows_ % stride_ == 0) {
      const auto k = static_cast<std::size_t>(rows_ / stride_);
      if (k < result_.log.samples.size()) {
        result_.log.samples[k] = row.sample;
        result_.tool_position.push_back(row.tool);
        result_.tau_dev.push_back(row.tau_dev);
      }
    }
    ++rows_;
  }

  RowRing& ring_;
  scenario::RunResult& result_;
  std::optional<analysis::RunLogWriter> writer_;
  analysis::LimitChecker checker_;
  analysis::RecoveryTracker recovery_;
  long stride_ = 1;
  long rows_ = 0;
  std::atomic<bool> stop_{false};
  bool finished_ = false;
  std::thread thread_;
};

// Logs each step into a slot of the ring (every slot sized at setup, text reserved).
class LogObserver final : public controller::StepObserver {
 public:
  LogObserver(RowRing& ring, scenario::RunResult& result, const robot::RobotModel& model,
              const CallbackRobot& robot, const LogRow& blank)
      : ring_(ring), result_(result), model_(model), robot_(robot), probe_(model), last_(blank) {}
  // The row of the next step: the callback's tick (the robot's clock), not the step count, so
  // that ticks without a step (lost packets, the robot holding between two motions) keep the
  // log on one time base; fill() repeats the last row over them.
  void set_row(long row) { row_ = row; }
  // Rows logged_ .. row_-1 had no step: the last row again, at their time, status no_step.
  void fill() {
    if (logged_ == 0) return;
    while (logged_ < row_) {
      last_.sample.t = static_cast<double>(logged_) * kDt;
      last_.sample.status.assign("no_step");
      hand_over();
      ++logged_;
    }
  }
  void on_step(const controller::StepRecord& r) override {
    if (r.data == nullptr) return;
    const controller::ControllerData& data = *r.data;
    analysis::RunLogSample& sample = last_.sample;
    sample.t = static_cast<double>(row_) * kDt;
    sample.behaviour.assign(to_string(data.behaviour));
    sample.q = r.state->q;
    sample.dq = r.state->dq;
    sample.q_d = data.q_d;
    sample.dq_d = data.dq_d;
    sample.tau = data.tau;
    sample.x_a = scenario::pose_row(data.context.X_Wa, hemisphere_a_);
    sample.x_d = scenario::pose_row(data.X_Wd, hemisphere_d_);
    sample.xdot_d = data.xdot_d;
    sample.f_h = robot_.f_ext();
    sample.status.assign(to_string(data.status));
    if (data.saturated) sample.status += "+tau_saturated";
    if (data.rate_limited) sample.status += "+rate_limited";
    robot::update(model_, probe_, r.state->q, zero_);
    last_.tool = robot::frame_pose(model_, probe_, model_.tool_frame()).translation();
    last_.tau_dev = (data.tau - robot::gravity(probe_)).cwiseAbs().maxCoeff();
    result_.max_solve_us = std::max(result_.max_solve_us, data.solve_us);
    hand_over();
    logged_ = row_ + 1;
  }
  void start(const Eigen::Isometry3d& X_Wa0) {
    Eigen::Quaterniond q(X_Wa0.linear());
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    hemisphere_a_ << q.w() + 1e-3, q.x(), q.y(), q.z();
    hemisphere_d_ = hemisphere_a_;
  }
  long logged() const { return logged_; }
  long lost() const { return lost_; }

 private:
  // Copies the row into the ring (sizes match: no allocation); a full ring loses it.
  void hand_over() {
    LogRow* slot = ring_.claim();
    if (slot == nullptr) {
      ++lost_;
      return;
    }
    slot->sample = last_.sample;
    slot->tool = last_.tool;
    slot->tau_dev = last_.tau_dev;
    ring_.publish();
  }

  RowRing& ring_;
  scenario::RunResult& result_;
  const robot::RobotModel& model_;
  const CallbackRobot& robot_;
  robot::RobotData probe_;
  LogRow last_;
  Eigen::VectorXd zero_ = Eigen::VectorXd::Zero(7);
  Eigen::Vector4d hemisphere_a_ = Eigen::Vector4d(1, 0, 0, 0);
  Eigen::Vector4d hemisphere_d_ = Eigen::Vector4d(1, 0, 0, 0);
  long logged_ = 0;
  long row_ = 0;
  long lost_ = 0;
};

LogRow blank_row() {
  LogRow row;
  analysis::RunLogSample& blank = row.sample;
  blank.q = blank.dq = blank.q_d = blank.dq_d = blank.tau = Eigen::VectorXd::Zero(7);
  blank.behaviour.reserve(16);
  blank.status.reserve(64);
  return row;
}

bool finite(const Array7& a) {
  return std::all_of(a.begin(), a.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

struct TorqueCallback::Impl {
  Impl(const scenario::Scenario& s, const robot::RobotModel& m, controller::Controller& c,
       tasks::TargetTask* t, const FrankaRunOptions& o, scenario::RunResult& r)
      : scenario(s),
        model(m),
        controller(c),
        target(t),
        options(o),
        result(r),
        adapter(m.joint_names()),
        ticks(std::max(1L, std::lround(s.duration / kDt))),
        blank(blank_row()),
        ring(o.log_buffer_rows, blank),
        drain(ring, r, s, m, o, ticks, blank.sample),
        observer(ring, r, m, adapter, blank),
        loop(c, adapter, &observer),
        robot_gravity(m) {
    // The documented stop's damping: the controller's K_qd (N·m·s/rad).
    const Eigen::VectorXd& K_qd = c.settings().K_qd;
    for (std::size_t i = 0; i < 7; ++i) {
      damping[i] = K_qd.size() == 7 ? K_qd(static_cast<Eigen::Index>(i)) : 10.0;
    }
    r.log.num_joints = 7;
    r.switches.reserve(256);
  }

  ::franka::Torques call(const ::franka::RobotState& s, ::franka::Duration period);
  // Rate-limited towards `tau`, finite; MotionFinished when `finish`.
  ::franka::Torques command(const Array7& tau, const Array7& tau_last, bool finish) const {
    Array7 filtered = tau;
    if (options.cutoff_frequency < ::franka::kMaxCutoffFrequency) {
      for (std::size_t i = 0; i < 7; ++i) {
        filtered[i] =
            ::franka::lowpassFilter(kDt, filtered[i], tau_last[i], options.cutoff_frequency);
      }
    }
    ::franka::Torques out(::franka::limitRate(::franka::kMaxTorqueRate, filtered, tau_last));
    if (!finite(out.tau_J)) out.tau_J = tau_last;  // cannot happen with finite inputs
    if (finish) return ::franka::MotionFinished(out);
    return out;
  }
  void fail(const char* what) {
    if (!stopping) {
      std::snprintf(failure.data(), failure.size(), "%s at t = %.3f s; stopped", what,
                    static_cast<double>(k) * kDt);
    }
    stopping = true;
  }

  const scenario::Scenario& scenario;
  const robot::RobotModel& model;
  controller::Controller& controller;
  tasks::TargetTask* target;
  FrankaRunOptions options;
  scenario::RunResult& result;
  CallbackRobot adapter;
  long ticks;
  LogRow blank;
  RowRing ring;
  LogDrain drain;  // after the ring (it reads it) and before the observer (it fills it)
  LogObserver observer;
  controller::ControlLoop loop;
  // The gravity the robot adds itself, from our model with the load the robot was told (none).
  robot::RobotData robot_gravity;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7), zero = Eigen::VectorXd::Zero(7);
  Array7 damping{};
  long k = -1;       // this callback's tick since the start (lost packets advance it too)
  long last_ms = 0;  // the robot's time stamp of the last call (ms)
  std::size_t next_target = 0;
  std::size_t next_grasp = 0;
  int pending = -1;                            // the payload grasp that ended the motion
  std::optional<robot::Payload> initial_load;  // told before the first call
  int switches_seen = 0;
  bool stopping = false;
  bool finished = false;  // finish() done
  long stop_ticks = 0;
  std::array<char, 256> failure{};
};

::franka::Torques TorqueCallback::Impl::call(const ::franka::RobotState& s,
                                             ::franka::Duration period) {
  // The tick on the robot's clock: + the period within a motion; across the gap between two
  // motions (a payload grasp), the difference of the robot's time stamps.
  const long now_ms = static_cast<long>(s.time.toMSec());
  if (k < 0) {
    k = 0;
  } else if (period.toMSec() == 0 && now_ms > last_ms) {
    k += now_ms - last_ms;
  } else {
    k += static_cast<long>(period.toMSec());
  }
  last_ms = now_ms;
  const Array7 zero_torque{};
  // The first command starts from the robot's tau_J_d (zero at a motion's start).
  const Array7 tau_last = finite(s.tau_J_d) ? s.tau_J_d : zero_torque;
  if (!finite(s.q) || !finite(s.dq)) {
    fail("non-finite robot state");
    return command(zero_torque, tau_last, true);
  }
  for (int i = 0; i < 7; ++i) q(i) = s.q[static_cast<std::size_t>(i)];
  Array7 tau_c{};
  if (!stopping) {
    const double t = static_cast<double>(k) * kDt;
    while (target != nullptr && next_target < scenario.target_events.size() &&
           scenario.target_events[next_target].t <= t + 0.5 * kDt) {
      target->set_target(
          scenario::target_pose(scenario.target_events[next_target], target->target()));
      ++next_target;
    }
    // Grasps: those without a payload change are the plant's alone (franka-sim welds the
    // object); one with a payload change ends this motion so that the robot can be told.
    while (next_grasp < scenario.grasps.size() && !scenario.grasps[next_grasp].payload &&
           scenario.grasps[next_grasp].t <= t + 0.5 * kDt) {
      ++next_grasp;
    }
    if (k > 0 && next_grasp < scenario.grasps.size() &&
        scenario.grasps[next_grasp].t <= t + 0.5 * kDt) {
      pending = static_cast<int>(next_grasp);
      return command(tau_last, tau_last, true);
    }
    adapter.set(t, s);
    if (k == 0) {
      const controller::StepStatus reset = loop.reset();
      if (reset != controller::StepStatus::kOk) fail(to_string(reset).data());
      robot::update(model, robot_gravity, q, zero);
      observer.start(robot::frame_pose(model, robot_gravity, model.tool_frame()));
      if (initial_load) controller.set_payload(*initial_load, kPayloadRampTime);
    }
    observer.set_row(k);
    observer.fill();
    const controller::StepStatus status = stopping ? controller::StepStatus::kOk : loop.step();
    if (status != controller::StepStatus::kOk) {
      fail(to_string(status).data());
    } else if (!stopping) {
      robot::update(model, robot_gravity, q, zero);
      const Eigen::VectorXd& g = robot::gravity(robot_gravity);
      for (std::size_t i = 0; i < 7; ++i) {
        const auto j = static_cast<Eigen::Index>(i);
        tau_c[i] = adapter.tau()(j) - g(j);
      }
      const controller::ComplianceSupervisor& supervisor = controller.supervisor();
      while (switches_seen < supervisor.num_events()) {
        const int kept = std::min(supervisor.num_events(), supervisor.max_events());
        const int index = kept - (supervisor.num_events() - switches_seen);
        if (index >= 0 && result.switches.size() < result.switches.capacity()) {
          controller::SwitchEvent event = supervisor.event(index);
          event.t = t;
          result.switches.push_back(event);
        }
        ++switches_seen;
      }
      if (k + 1 >= ticks) return command(tau_c, tau_last, true);
      return command(tau_c, tau_last, false);
    }
  }
  // The documented stop: joint damping only (the robot adds gravity) until the arm is still
  // (|q̇| < 0.02 rad/s) or 0.5 s have passed; then the motion ends and the robot holds.
  ++stop_ticks;
  double speed = 0.0;
  for (std::size_t i = 0; i < 7; ++i) {
    tau_c[i] = -damping[i] * s.dq[i];
    speed = std::max(speed, std::abs(s.dq[i]));
  }
  return command(tau_c, tau_last, speed < 0.02 || stop_ticks >= 500);
}

TorqueCallback::TorqueCallback(const scenario::Scenario& scenario, const robot::RobotModel& model,
                               controller::Controller& controller, tasks::TargetTask* target,
                               const FrankaRunOptions& options, scenario::RunResult& result)
    : impl_(std::make_unique<Impl>(scenario, model, controller, target, options, result)) {}
TorqueCallback::~TorqueCallback() {
  if (impl_) finish();
}

::franka::Torques TorqueCallback::operator()(const ::franka::RobotState& state,
                                             ::franka::Duration period) {
  return impl_->call(state, period);
}
int TorqueCallback::pending_grasp() const {
  return impl_->pending;
}
void TorqueCallback::load_told(const robot::Payload& load) {
  Impl& m = *impl_;
  m.robot_gravity.set_payload(load);
  if (m.k < 0) {
    m.initial_load = load;  // the controller's ramp starts after its reset at the first call
  } else {
    m.controller.set_payload(load, kPayloadRampTime);
  }
  if (m.pending >= 0) {
    m.next_grasp = static_cast<std::size_t>(m.pending) + 1;
  } else {
    // Before the first call: the grasps at t = 0.
    while (m.next_grasp < m.scenario.grasps.size() &&
           m.scenario.grasps[m.next_grasp].t <= 0.5 * kDt) {
      ++m.next_grasp;
    }
  }
  m.pending = -1;
}
void TorqueCallback::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.finished = true;
  m.drain.finish();
  const long lost = m.observer.lost();
  if (lost > 0) {
    // Beside a write error of the file, if any: both are why the log is incomplete.
    if (!m.result.log_error.empty()) m.result.log_error += "; ";
    m.result.log_error += std::to_string(lost) +
                          " log row(s) lost: the log writer fell behind the " +
                          std::to_string(m.options.log_buffer_rows) +
                          "-row buffer (the log, its limit check and figures miss them)";
  }
}
std::string TorqueCallback::failure() const {
  return impl_->failure.data();
}
bool TorqueCallback::stopping() const {
  return impl_->stopping;
}
long TorqueCallback::logged() const {
  return impl_->observer.logged();
}

}  // namespace ahqp::franka
