#include <ahqp/faults/faulty_robot.hpp>

#include <limits>

namespace ahqp::faults {

FaultyRobot::FaultyRobot(robot::RobotInterface& robot, FaultSchedule schedule,
                         std::uint64_t noise_seed)
    : robot_(robot),
      schedule_(std::move(schedule)),
      noise_seed_(noise_seed),
      random_(noise_seed),
      forwarded_tau_(Eigen::VectorXd::Zero(robot.num_joints())),
      started_(static_cast<std::size_t>(schedule_.capacity()), false) {
  held_.resize(robot.num_joints());
}

void FaultyRobot::reset() {
  random_ = SeededRandom(noise_seed_);
  have_held_ = have_forwarded_ = false;
  forwarded_tau_.setZero();
  std::fill(started_.begin(), started_.end(), false);
  tick_ = 0;
  events_started_ = 0;
  faulty_ticks_.fill(0);
}

void FaultyRobot::set_schedule(const FaultSchedule& schedule) {
  // Copies into the reserved storage; a larger schedule than the first one would allocate.
  schedule_.clear();
  for (const FaultEvent& event : schedule.events()) {
    if (schedule_.add(event) != FaultScheduleError::kNone) break;
  }
  reset();
}

robot::RobotInterfaceStatus FaultyRobot::read_state(robot::RobotState& state) {
  const robot::RobotInterfaceStatus status = robot_.read_state(state);
  if (status == robot::RobotInterfaceStatus::kSizeMismatch) return status;

  bool stale = false, noisy = false;
  for (int k = 0; k < schedule_.size(); ++k) {
    const FaultEvent& event = schedule_.event(k);
    if (!event.active(tick_)) continue;
    if (!started_[static_cast<std::size_t>(k)]) {
      started_[static_cast<std::size_t>(k)] = true;
      ++events_started_;
    }
    if (event.kind == FaultKind::kStale && have_held_) stale = true;
  }
  if (stale) {
    state.t = held_.t;
    state.q = held_.q;
    state.dq = held_.dq;
  } else {
    held_.t = state.t;
    held_.q = state.q;
    held_.dq = state.dq;
    have_held_ = true;
  }
  for (const FaultEvent& event : schedule_.events()) {
    if (!event.active(tick_) || event.kind != FaultKind::kNoise) continue;
    for (Eigen::Index i = 0; i < state.q.size(); ++i) state.q[i] += event.value * random_.normal();
    const double sigma_dq = event.value * event.velocity_noise_ratio;
    for (Eigen::Index i = 0; i < state.dq.size(); ++i) state.dq[i] += sigma_dq * random_.normal();
    noisy = true;
  }
  for (const FaultEvent& event : schedule_.events()) {
    if (!event.active(tick_)) continue;
    if (event.kind != FaultKind::kNaN && event.kind != FaultKind::kInf) continue;
    Eigen::VectorXd& target = event.channel == MeasuredChannel::kPosition ? state.q : state.dq;
    if (event.joint >= target.size()) continue;
    constexpr double inf = std::numeric_limits<double>::infinity();
    target[event.joint] = event.kind == FaultKind::kNaN ? std::numeric_limits<double>::quiet_NaN()
                                                        : (event.value >= 0.0 ? inf : -inf);
    ++faulty_ticks_[static_cast<std::size_t>(event.kind)];
  }
  if (stale) ++faulty_ticks_[static_cast<std::size_t>(FaultKind::kStale)];
  if (noisy) ++faulty_ticks_[static_cast<std::size_t>(FaultKind::kNoise)];
  return status;
}

robot::RobotInterfaceStatus FaultyRobot::write_torque(
    double t, const Eigen::Ref<const Eigen::VectorXd>& tau) {
  bool dropped = false;
  for (const FaultEvent& event : schedule_.events()) {
    if (event.kind == FaultKind::kDroppedCommand && event.active(tick_)) dropped = true;
  }
  ++tick_;
  if (dropped && have_forwarded_) {
    ++faulty_ticks_[static_cast<std::size_t>(FaultKind::kDroppedCommand)];
    return robot_.write_torque(t, forwarded_tau_);
  }
  const robot::RobotInterfaceStatus status = robot_.write_torque(t, tau);
  if (status == robot::RobotInterfaceStatus::kOk && tau.size() == forwarded_tau_.size()) {
    forwarded_tau_ = tau;
    have_forwarded_ = true;
  }
  return status;
}

}  // namespace ahqp::faults
