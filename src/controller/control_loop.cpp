#include <ahqp/controller/control_loop.hpp>

#include <chrono>
#include <stdexcept>
#include <string>

namespace ahqp::controller {

std::string_view to_string(StepStatus status) {
  switch (status) {
    case StepStatus::kOk:
      return "ok";
    case StepStatus::kReadFailed:
      return "read_failed";
    case StepStatus::kBadState:
      return "bad_state";
    case StepStatus::kControllerFault:
      return "controller_fault";
    case StepStatus::kBadCommand:
      return "bad_command";
    case StepStatus::kWriteFailed:
      return "write_failed";
  }
  return "unknown";
}

bool continues(StepStatus status) {
  return status == StepStatus::kOk || status == StepStatus::kBadState ||
         status == StepStatus::kControllerFault;
}

ControlLoop::ControlLoop(Controller& controller, robot::RobotInterface& robot,
                         StepObserver* observer)
    : controller_(controller), robot_(robot), observer_(observer) {
  const int n = static_cast<int>(controller.data().tau.size());
  if (robot.num_joints() != n) {
    throw std::invalid_argument("ControlLoop: the robot has " + std::to_string(robot.num_joints()) +
                                " joints, the controller " + std::to_string(n));
  }
  state_.resize(n);
}

StepStatus ControlLoop::reset() {
  if (robot_.read_state(state_) != robot::RobotInterfaceStatus::kOk) return StepStatus::kReadFailed;
  if (!state_.q.allFinite() || !state_.dq.allFinite()) return StepStatus::kBadState;
  controller_.reset(state_.q, state_.dq);
  steps_ = 0;
  fresh_ = true;
  return StepStatus::kOk;
}

StepStatus ControlLoop::finish(StepStatus status, bool ticked, double tick_us) {
  if (observer_ != nullptr) {
    StepRecord record;
    record.index = steps_;
    record.status = status;
    record.state = &state_;
    record.data = ticked ? &controller_.data() : nullptr;
    record.tick_us = tick_us;
    observer_->on_step(record);
  }
  ++steps_;
  return status;
}

StepStatus ControlLoop::step() {
  if (!fresh_ && robot_.read_state(state_) != robot::RobotInterfaceStatus::kOk) {
    return finish(StepStatus::kReadFailed, false, 0.0);
  }
  fresh_ = false;
  const bool finite = state_.q.allFinite() && state_.dq.allFinite();
  const auto start = std::chrono::steady_clock::now();
  const TickStatus tick = controller_.tick(state_.q, state_.dq);
  const double tick_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  const Eigen::VectorXd& tau = controller_.data().tau;
  if (!tau.allFinite()) return finish(StepStatus::kBadCommand, true, tick_us);
  const StepStatus ticked = !finite          ? StepStatus::kBadState
                            : is_fault(tick) ? StepStatus::kControllerFault
                                             : StepStatus::kOk;
  if (observer_ != nullptr) {
    StepRecord record;
    record.index = steps_;
    record.status = finite ? StepStatus::kOk : StepStatus::kBadState;
    record.state = &state_;
    record.data = &controller_.data();
    record.tick_us = tick_us;
    observer_->on_command(record);
  }
  if (robot_.write_torque(state_.t, tau) != robot::RobotInterfaceStatus::kOk) {
    return finish(StepStatus::kWriteFailed, true, tick_us);
  }
  return finish(ticked, true, tick_us);
}

StepStatus ControlLoop::run(long ticks) {
  for (long k = 0; k < ticks; ++k) {
    const StepStatus status = step();
    if (status != StepStatus::kOk) return status;
  }
  return StepStatus::kOk;
}

}  // namespace ahqp::controller
