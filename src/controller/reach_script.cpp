#include <ahqp/controller/reach_script.hpp>
#include <ahqp/tasks/so3.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <cmath>

namespace ahqp::controller {
namespace {

// Time-scripted events of one cycle (s).
constexpr double kRemoveAt = 0.6;
constexpr double kRestoreAt = 0.9;

}  // namespace

ReachScript::ReachScript(const robot::RobotModel& model, tasks::Layout layout) : model_(model) {
  DefaultStackOptions options;
  options.layout = layout;
  ControllerSettings settings;
  settings.supervisor.enabled = false;  // the script makes the behaviour's edits itself
  controller_ =
      std::make_unique<Controller>(model, make_default_stack(model, options, &ids_), settings);
  const int n = model.num_joints();
  q_ = model.home();
  dq_ = Eigen::VectorXd::Zero(n);
  q_measured_ = q_;
  push_ = Eigen::VectorXd::Zero(n);
  if (ids_.target >= 0) target_ = &controller_->stack().target_task(ids_.target);
  controller_->reset(q_, dq_);
  X_first_ = controller_->data().X_Wd;
  X_first_.translation() << 0.7, 0.0, 0.4;
  X_second_ = X_first_;
  X_second_.translation() << 0.42, 0.08, 0.24;
  X_reference_ = controller_->data().X_Wd;
}

TickStatus ReachScript::step() {
  const double dt = controller_->settings().dt;
  const long cycle_ticks = std::lround(kCycleSeconds / dt);
  const long k = tick_ % cycle_ticks;
  const long remove_tick = std::lround(kRemoveAt / dt);
  const long restore_tick = std::lround(kRestoreAt / dt);
  Stack& stack = controller_->stack();
  const bool augmented = stack.layout().augmented();
  if (augmented) {
    tasks::TargetTask& target = *target_;
    if (k == 0) target.set_target(X_first_);
    if (k == remove_tick) stack.swap(ids_.target, ids_.yield);
    if (k == restore_tick) {
      target.reset_target(controller_->data().X_Wd);
      target.set_target(X_second_);
      stack.swap(ids_.yield, ids_.target);
    }
  } else {
    // The classical layout gets x_d from outside: a speed-capped first-order path to the same
    // targets, held still while the target is removed.
    const Eigen::Isometry3d& goal = k < remove_tick ? X_first_ : X_second_;
    tasks::Vector6d xdot = tasks::Vector6d::Zero();
    if (k < remove_tick || k >= restore_tick) {
      xdot = 4.0 * tasks::pose_error(goal, X_reference_);
      const double speed = xdot.head<3>().norm();
      if (speed > 0.5) xdot *= 0.5 / speed;
    }
    X_reference_ = tasks::integrate_pose(X_reference_, xdot, dt);
    controller_->set_cartesian_reference(X_reference_, xdot);
  }
  // The push: the measured q of joints 1 and 2 departs from q_d by up to 0.05 rad and returns,
  // between the removal and the restoration (a person moving the arm).
  const double t = (k - remove_tick) * dt;
  const double span = kRestoreAt - kRemoveAt;
  const double amplitude = t >= 0.0 && t < span ? 0.05 * std::sin(M_PI * t / span) : 0.0;
  push_(0) = amplitude;
  push_(1) = -0.5 * amplitude;
  q_measured_ = q_;
  q_measured_ += push_;
  const TickStatus status = controller_->tick(q_measured_, dq_);
  q_ = controller_->data().q_d;
  dq_ = controller_->data().dq_d;
  ++tick_;
  return status;
}

}  // namespace ahqp::controller
