#include <ahqp/controller/controller.hpp>
#include <ahqp/controller/joint_impedance.hpp>
#include <ahqp/tasks/cartesian_limits_constraint.hpp>
#include <ahqp/tasks/so3.hpp>
#include <ahqp/tasks/target_task.hpp>
#include <ahqp/tasks/velocity_interval.hpp>
#include <ahqp/tasks/yield_task.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ahqp::controller {
namespace {

bool all_finite(const Eigen::Ref<const Eigen::VectorXd>& v) {
  return v.allFinite();
}

// The safe state brakes at this fraction of the joints' acceleration and jerk limits.
constexpr double kSafeBrakingFraction = 0.999;

bool valid_gains(const Eigen::VectorXd& gains, int n) {
  return gains.size() == n && gains.allFinite() && (gains.array() >= 0.0).all();
}

// Rows of a level whose value at x lies on one of its bounds (to a relative 1e-9): the hard
// limits that shape this tick's command. Counted from the rows, not from the solver's active set
// (which may keep rows it has not released yet).
int count_rows_on_bounds(const solver::HlspLevel& level, const Eigen::VectorXd& x) {
  auto on_bound = [](double value, double lower, double upper) {
    const double tol_lo = 1e-9 * std::max(1.0, std::abs(lower));
    const double tol_up = 1e-9 * std::max(1.0, std::abs(upper));
    return value <= lower + tol_lo || value >= upper - tol_up;
  };
  int count = 0;
  for (int i = 0; i < level.num_bounds(); ++i) {
    const double value = level.bound_coefficient()(i) * x(level.bound_index()(i));
    count += on_bound(value, level.bound_lower()(i), level.bound_upper()(i)) ? 1 : 0;
  }
  for (int i = 0; i < level.num_inequalities(); ++i) {
    const double value = level.C().row(i).dot(x);
    count += on_bound(value, level.lower()(i), level.upper()(i)) ? 1 : 0;
  }
  return count;
}

// Clamps x into the bound rows of `level` (one variable each: coefficient · x_index in
// [lower, upper]). The solver meets them to its feasibility tolerance, and in rare active-set
// paths by less (2e-7 rad/s on a q̇ bound was seen, 2e-5 of an acceleration limit); the hard
// level's bounds are the robot's limits, so they are made to hold exactly. Returns the largest
// correction.
double clamp_to_bounds(const solver::HlspLevel& level, Eigen::VectorXd& x) {
  double largest = 0.0;
  for (int i = 0; i < level.num_bounds(); ++i) {
    const double a = level.bound_coefficient()(i);
    const double lower = level.bound_lower()(i), upper = level.bound_upper()(i);
    if (!(a != 0.0) || !(lower <= upper)) continue;
    const int index = level.bound_index()(i);
    const double value = a * x(index);
    const double clamped = std::clamp(value, lower, upper);
    if (clamped != value) {
      largest = std::max(largest, std::abs(clamped - value));
      x(index) = clamped / a;
    }
  }
  return largest;
}

}  // namespace

ControllerError ControllerSettings::validate(int n) {
  // Empty gains are the robot model's (filled by the Controller from its robot folder); the
  // braking gain defaults to the damping.
  if (K_brake.size() == 0 && K_qd.size() == n) K_brake = K_qd;
  const auto bad_size = [n](const Eigen::VectorXd& v) { return v.size() != 0 && v.size() != n; };
  if (bad_size(K_qp) || bad_size(K_qd) || bad_size(K_brake)) return ControllerError::kSizeMismatch;
  const auto bad_gain = [n](const Eigen::VectorXd& v) {
    return v.size() != 0 && !valid_gains(v, n);
  };
  if (bad_gain(K_qp) || bad_gain(K_qd) || bad_gain(K_brake)) {
    return ControllerError::kBadGain;
  }
  if (!(dt > 0.0) || !std::isfinite(dt) || !(position_margin >= 0.0) || !(velocity_factor >= 1.0) ||
      max_bridged_ticks < 0 || !(rest_speed > 0.0) || !std::isfinite(rest_speed) ||
      !(rest_filter_time >= 0.0) || !std::isfinite(rest_filter_time) ||
      !(speed_guard_fraction > 0.0) || !std::isfinite(speed_guard_fraction) ||
      !(speed_guard_gain >= 0.0) || !std::isfinite(speed_guard_gain) ||
      !(overspeed_factor >= 1.0) || std::isnan(overspeed_factor) || !supervisor.valid() ||
      !(brake_catch_fraction >= 0.0 && brake_catch_fraction <= 0.5) ||
      !(measurement_filter_time >= 0.0) || !std::isfinite(measurement_filter_time) ||
      !gravity_estimate.valid() || solver.validate() != solver::HlspError::kNone) {
    return ControllerError::kBadSettings;
  }
  return ControllerError::kNone;
}

Controller::Controller(const robot::RobotModel& model, Stack stack, ControllerSettings settings)
    : model_(model),
      robot_data_(model),
      stack_(std::move(stack)),
      settings_(std::move(settings)),
      supervisor_(settings_.supervisor, 256, model.num_joints()),
      measurement_filter_(model.num_joints()),
      lag_(model.num_joints()),
      gravity_(model, settings_.gravity_estimate, settings_.dt) {
  const int n = model.num_joints();
  const tasks::VariableLayout layout = stack_.layout();
  if (layout.n != n || !layout.valid()) {
    throw std::invalid_argument(
        "controller: the stack's layout has n = " + std::to_string(layout.n) + ", the model " +
        model.name() + " has " + std::to_string(n) + " joints");
  }
  // Default gains come from the robot's folder (robot.yaml gains), never from another robot.
  if (settings_.K_qp.size() == 0) settings_.K_qp = model.description().stiffness;
  if (settings_.K_qd.size() == 0) settings_.K_qd = model.description().damping;
  if (settings_.K_qp.size() == 0 || settings_.K_qd.size() == 0) {
    throw std::invalid_argument(
        "controller: no joint gains: the settings give no K_qp/K_qd and the robot model " +
        model.file().string() + " has no robot folder gains (robot.yaml 'gains', " +
        "docs/robot-model.md)");
  }
  const ControllerError error = settings_.validate(n);
  if (error != ControllerError::kNone) {
    throw std::invalid_argument("controller settings: " + std::string(to_string(error)));
  }
  frame_ = settings_.frame >= 0 ? settings_.frame : model.tool_frame();
  const solver::HlspCapacity capacity = stack_.capacity();
  problems_.reserve(2);
  solvers_.reserve(2);
  for (int k = 0; k < 2; ++k) {
    problems_.emplace_back(capacity);
    solvers_.emplace_back(capacity, settings_.solver);
  }
  for (int id : stack_.ids_of(&tasks::Task::as_cartesian_limits)) {
    boxes_.push_back(&stack_.cartesian_limits(id));
  }
  const std::vector<int> yields = stack_.ids_of(&tasks::Task::as_yield);
  set_supervised_tasks(stack_.ids_of(&tasks::Task::as_target), yields.empty() ? -1 : yields.back());
  // The supervisor judges the external torque K_qp (q − q_d − l − o) in radians of the robot
  // folder's default stiffness (robot.yaml gains), so that a stiffer impedance does not need a
  // larger force to switch.
  if (model.description().stiffness.size() == n) {
    // Dry friction holds up to friction_torque at rest and opposes every motion: a joint whose
    // threshold torque (threshold × K_ref) is below it is judged on at most 80 % friction
    // (docs/controller.md, "Friction").
    Eigen::VectorXd weights = settings_.K_qp.cwiseQuotient(model.description().stiffness);
    const SupervisorSettings& sup = settings_.supervisor;
    for (int i = 0; i < n; ++i) {
      const double torque = sup.threshold * model.description().stiffness(i);
      if (torque > 0.0) weights(i) /= std::max(1.0, sup.friction_torque / (0.8 * torque));
    }
    supervisor_.set_joint_weights(weights);
  }
  data_.context = tasks::TickContext(layout);
  data_.context.dt = settings_.dt;
  data_.context.limits = &model.limits();
  data_.context.K_qp = &settings_.K_qp;  // for the joint limits' lag-aware speed piece
  data_.context.K_qd = &settings_.K_qd;
  data_.context.model = &model_;
  data_.context.data = &robot_data_;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  data_.q_d = data_.dq_d = data_.ddq_d = zero;
  data_.tau = data_.tau_unlimited = data_.tau_prev = zero;
  data_.q_valid = data_.dq_valid = data_.q_d_safe = zero;
  data_.dq_d_safe = data_.ddq_d_safe = zero;
  data_.q_read_prev = data_.dq_read_prev = data_.q_bridged = data_.dq_bridged = zero;
  data_.q_lag_fresh = data_.dq_lag_fresh = zero;
  data_.dq_rest = data_.q_catch = zero;
  data_.chi = Eigen::VectorXd::Zero(layout.num_variables());
  data_.chi_other = data_.chi;
  reset(model.home(), zero);
}

void Controller::set_supervised_tasks(std::vector<int> target_tasks, int yield_task) {
  std::vector<tasks::TargetTask*> targets;
  for (int id : target_tasks) targets.push_back(&stack_.target_task(id));  // throws if not one
  tasks::YieldTask* yield = yield_task == -1 ? nullptr : &stack_.yield_task(yield_task);
  target_tasks_ = std::move(target_tasks);
  targets_ = std::move(targets);
  yield_task_ = yield_task;
  yield_ = yield;
  // Sized here, so that handing it the supervisor's offset at a switch does not allocate.
  if (yield_ != nullptr) {
    yield_->set_offset(Eigen::VectorXd::Zero(model_.num_joints()));
    // The admittance of the free behaviour reads the wrench the joint springs hold (issue 12.1).
    yield_->set_joint_gains(settings_.K_qp, settings_.K_qd);
  }
}

const solver::HlspProblem& Controller::problem() const {
  return problems_[static_cast<std::size_t>(slot_)];
}

const solver::HlspResult& Controller::result() const {
  return solvers_[static_cast<std::size_t>(slot_)].result();
}

const solver::HlspProblem& Controller::requested_problem() const {
  return problems_[static_cast<std::size_t>(1 - slot_)];
}

const solver::HlspResult& Controller::requested_result() const {
  return solvers_[static_cast<std::size_t>(1 - slot_)].result();
}

robot::PayloadError Controller::set_payload(const robot::Payload& payload, double ramp_time) {
  if (!(ramp_time >= 0.0 && std::isfinite(ramp_time))) return robot::PayloadError::bad_ramp_time;
  const robot::PayloadError error = robot::validate(payload);
  if (error != robot::PayloadError::none) return error;
  payload_from_ = robot::interpolate(payload_from_, payload_to_, payload_progress_);
  payload_to_ = payload;
  payload_ramp_time_ = ramp_time;
  payload_progress_ = 0.0;
  if (ramp_time == 0.0) step_payload_ramp();
  // An announced grasp or release: the gravity-error estimate identifies what the announcement
  // got wrong once the ramp is through (nobody touches the arm meanwhile, the caller vouches).
  if (settings_.gravity_estimate.identify_at_grasp &&
      supervisor_.behaviour() == Behaviour::kConstrained)
    gravity_.identify(ramp_time + settings_.gravity_estimate.identify_time);
  return robot::PayloadError::none;
}

void Controller::step_payload_ramp() {
  if (payload_progress_ >= 1.0) return;
  payload_progress_ = payload_ramp_time_ > 0.0
                          ? std::min(1.0, payload_progress_ + settings_.dt / payload_ramp_time_)
                          : 1.0;
  // The sum of the steps may fall a rounding short of 1: that is the last step, not one more.
  if (payload_progress_ > 1.0 - 1e-9) payload_progress_ = 1.0;
  // Cannot fail: a mixture of two validated payloads is valid (robot::interpolate), and at the
  // end it is the requested payload itself.
  robot_data_.set_payload(robot::interpolate(payload_from_, payload_to_, payload_progress_));
}

ControllerError Controller::set_cartesian_reference(const Eigen::Isometry3d& X_Wd,
                                                    const tasks::Vector6d& xdot_d) {
  if (stack_.layout().augmented()) return ControllerError::kNotClassical;
  X_Wd_classical_ = X_Wd;
  xdot_d_classical_ = xdot_d;
  return ControllerError::kNone;
}

void Controller::load_measured_state(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& dq) {
  tasks::TickContext& c = data_.context;
  robot::update(model_, robot_data_, q, dq);
  c.q = q;
  c.dq = dq;
  c.X_Wa = robot::frame_pose(model_, robot_data_, frame_);
  robot::frame_jacobian(model_, robot_data_, frame_, c.J);
  c.H = robot::mass_matrix(robot_data_);
  c.m = robot::bias(robot_data_);
  c.g = robot::gravity(robot_data_);
}

void Controller::anchor_references() {
  tasks::TickContext& c = data_.context;
  const robot::JointLimits& limits = model_.limits();
  // q_d: the measured q, clamped into the ranges (a start or a push beyond them is pulled back
  // by the joint impedance, no reference outside its range is ever commanded).
  c.q_d_prev = c.q.cwiseMax(limits.q_min).cwiseMin(limits.q_max);
  c.dq_d_prev.setZero();
  c.ddq_d_prev.setZero();
  c.X_Wd_prev = c.X_Wa;
  for (const tasks::CartesianLimitsConstraint* constraint : boxes_) {
    const tasks::CartesianLimits& box = constraint->limits();
    if (!box.position) continue;
    c.X_Wd_prev.translation() = c.X_Wd_prev.translation().cwiseMax(box.p_min).cwiseMin(box.p_max);
  }
  c.xdot_d_prev.setZero();
  c.xddot_d_prev.setZero();
  c.xdot_d_ref.setZero();
  c.chi_prev.setZero();
  X_Wd_classical_ = c.X_Wd_prev;
  xdot_d_classical_.setZero();

  data_.q_d = c.q_d_prev;
  data_.dq_d.setZero();
  data_.ddq_d.setZero();
  data_.X_Wd = c.X_Wd_prev;
  data_.xdot_d.setZero();
  data_.chi.setZero();
  data_.q_d_safe = data_.q_d;
  data_.dq_d_safe.setZero();
  data_.ddq_d_safe.setZero();
  data_.e_q = (c.q - data_.q_d).cwiseAbs().maxCoeff();
  data_.q_lag_fresh.setZero();  // the references start at the arm
  data_.dq_lag_fresh.setZero();
  stack_.finish_transition();
  placement_changes_seen_ = stack_.placement_changes();
  lag_.reset();
  for (solver::HlspSolver& solver : solvers_) solver.reset_warm_start();
}

void Controller::reset(const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& dq) {
  payload_ramp_time_ = 0.0;  // a ramp in progress completes at once
  step_payload_ramp();
  load_measured_state(q, dq);
  measurement_filter_.reset(q, dq);
  const tasks::TickContext& c = data_.context;
  supervisor_.reset();
  gravity_.reset(robot_data_, dq);
  gravity_freeze_left_ = 0.0;
  if (yield_ != nullptr) yield_->restart();
  anchor_references();
  data_.tau = c.g;
  data_.tau_unlimited = c.g;
  data_.tau_prev = c.g;
  data_.q_valid = q;
  data_.dq_valid = dq;
  data_.q_read_prev = q;
  data_.dq_read_prev = dq;
  data_.stale_run = 0;
  data_.bridged_ticks = 0;
  data_.dq_rest = dq;
  data_.rest_run = 0;
  data_.brake_caught = false;
  data_.status = data_.fault = TickStatus::kOk;
  data_.safe_state = data_.braking = data_.saturated = data_.rate_limited = false;
  data_.ticks = data_.tau_saturated_ticks = data_.rate_limited_ticks = 0;
  data_.active_inequality_ticks = data_.safe_state_entries = 0;
  data_.braking_entries = data_.braking_exits = data_.braking_ticks = 0;
  data_.hard_bound_corrections = 0;
  data_.hard_bound_correction = 0.0;
  data_.t = 0.0;
  data_.behaviour = supervisor_.behaviour();
}

TickStatus Controller::tick(const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& dq) {
  ++data_.ticks;
  data_.t += settings_.dt;
  data_.saturated = data_.rate_limited = false;
  data_.solve_us = 0.0;
  data_.solver_iterations = 0;
  data_.shared_levels = 0;
  data_.status = TickStatus::kOk;
  step_payload_ramp();  // before the model update: this tick's g, H, m carry the ramp's payload
  if (data_.safe_state) {
    const Reading reading = read_measurement(q, dq);
    data_.status = TickStatus::kSafeStateHeld;
    safe_state_command(reading);
    return data_.status;
  }
  if (!data_.braking) {
    // The last safe reference, should a stage of this tick fail: the references of the last good
    // tick, from which the safe state (or the braking mode) brakes.
    data_.q_d_safe = data_.context.q_d_prev;
    data_.dq_d_safe = data_.context.dq_d_prev;
    data_.ddq_d_safe = data_.context.ddq_d_prev;
  }
  const Reading reading = read_measurement(q, dq);
  switch (reading) {
    case Reading::kNonFinite:
      enter_safe_state(TickStatus::kNonFiniteMeasurement);
      return data_.status;
    case Reading::kWrongSize:
      enter_safe_state(TickStatus::kMeasurementOutOfRange);
      return data_.status;
    case Reading::kFrozen:
      enter_safe_state(TickStatus::kFrozenMeasurement);
      return data_.status;
    case Reading::kOutOfRange:
      if (!data_.braking) enter_braking();
      braking_command();
      return data_.status;
    case Reading::kFresh:
      break;
  }
  if (data_.braking) {
    if (!braking_done(reading)) {
      braking_command(true);
      return data_.status;
    }
    leave_braking();
  } else if (overspeed()) {
    enter_braking();
    braking_command();
    return data_.status;
  }
  stack_.advance(data_.context);
  if (!assemble() || !solve()) {
    enter_safe_state(TickStatus::kSolverFailed);
    return data_.status;
  }
  integrate_references();
  if (data_.status == TickStatus::kNonFiniteCommand) {
    enter_safe_state(data_.status);
    return data_.status;
  }
  supervise();
  joint_impedance_stage();
  limit_output();
  if (data_.status == TickStatus::kNonFiniteCommand) enter_safe_state(data_.status);
  return data_.status;
}

Controller::Reading Controller::read_measurement(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                 const Eigen::Ref<const Eigen::VectorXd>& dq) {
  const robot::JointLimits& limits = model_.limits();
  const Eigen::Index n = model_.num_joints();
  if (q.size() != n || dq.size() != n) return Reading::kWrongSize;
  if (!all_finite(q) || !all_finite(dq)) return Reading::kNonFinite;
  // A repeat of the previous measurement while moving: bridge it by extrapolation; beyond
  // max_bridged_ticks the sensor is frozen.
  const bool repeat = (q.array() == data_.q_read_prev.array()).all() &&
                      (dq.array() == data_.dq_read_prev.array()).all() && (dq.array() != 0.0).any();
  data_.q_read_prev = q;
  data_.dq_read_prev = dq;
  data_.stale_run = repeat ? data_.stale_run + 1 : 0;
  if (data_.stale_run > settings_.max_bridged_ticks) return Reading::kFrozen;
  const tasks::TickContext& reference = data_.context;
  if (repeat && !data_.braking && !data_.safe_state) {
    // The arm follows its reference (the impedance law makes it) with the lag of the last fresh
    // measurement: the error terms of (5) hold still while the sensor repeats itself.
    data_.q_bridged = reference.q_d_prev + data_.q_lag_fresh;
    data_.dq_bridged = reference.dq_d_prev + data_.dq_lag_fresh;
    ++data_.bridged_ticks;
  } else if (repeat) {
    data_.q_bridged = data_.q_valid + data_.dq_valid * settings_.dt;
    data_.dq_bridged = data_.dq_valid;
    ++data_.bridged_ticks;
  } else {
    data_.q_bridged = q;
    data_.dq_bridged = dq;
    if (!data_.braking && !data_.safe_state) {
      data_.q_lag_fresh = q - reference.q_d_prev;
      data_.dq_lag_fresh = dq - reference.dq_d_prev;
    }
  }
  // The rows, the supervisor and (5) see the estimate q̂: measurement noise would otherwise enter
  // every reference through x_a, the posture and the yield task (docs/controller.md).
  load_measured_state(measurement_filter_.update(settings_.dt, settings_.measurement_filter_time,
                                                 data_.q_bridged, data_.dq_bridged),
                      data_.dq_bridged);
  data_.q_valid = data_.q_bridged;
  data_.dq_valid = data_.dq_bridged;
  tasks::TickContext& c = data_.context;
  if (!stack_.layout().augmented()) {
    c.X_Wd_prev = X_Wd_classical_;
    c.xdot_d_ref = xdot_d_classical_;
  }
  const double margin = settings_.position_margin;
  const Eigen::VectorXd& qm = data_.q_bridged;
  if ((qm.array() < limits.q_min.array() - margin).any() ||
      (qm.array() > limits.q_max.array() + margin).any() ||
      (data_.dq_bridged.array().abs() > settings_.velocity_factor * limits.dq_max.array()).any()) {
    return Reading::kOutOfRange;
  }
  return Reading::kFresh;
}

bool Controller::assemble() {
  if (stack_.placement_changes() != placement_changes_seen_) {
    // The requested placement, solved in the other slot during the transition, is now in use.
    placement_changes_seen_ = stack_.placement_changes();
    slot_ = 1 - slot_;
  }
  const auto slot = static_cast<std::size_t>(slot_);
  if (stack_.assemble(data_.context, false, problems_[slot]) != solver::HlspError::kNone) {
    return false;
  }
  data_.in_transition = stack_.in_transition();
  if (data_.in_transition && stack_.assemble(data_.context, true, problems_[1 - slot],
                                             &problems_[slot]) != solver::HlspError::kNone) {
    return false;
  }
  return true;
}

bool Controller::solve() {
  const auto slot = static_cast<std::size_t>(slot_);
  // During a transition the levels above the changed one are the same in both problems: the
  // requested problem's solve continues from the state the first one kept after them.
  const int shared = data_.in_transition ? stack_.first_changed_level() : 0;
  const solver::HlspResult& result = solvers_[slot].solve(problems_[slot], shared);
  data_.solver_status = result.status;
  data_.solve_us += result.solve_us;
  data_.solver_iterations += result.iterations;
  if (result.status == solver::HlspStatus::kInvalidInput) return false;
  data_.chi = result.x;
  if (data_.in_transition) {
    const solver::HlspResult& other =
        solvers_[1 - slot].solve_resumed(problems_[1 - slot], solvers_[slot]);
    data_.shared_levels = other.resumed_levels;
    data_.solve_us += other.solve_us;
    data_.solver_iterations += other.iterations;
    if (other.status == solver::HlspStatus::kInvalidInput) return false;
    if (other.status != solver::HlspStatus::kOptimal) data_.solver_status = other.status;
    const double s = stack_.blend();
    data_.chi_other = other.x;
    data_.chi *= 1.0 - s;
    data_.chi += s * data_.chi_other;
  }
  if (data_.solver_status == solver::HlspStatus::kIterationLimit) {
    data_.status = TickStatus::kSolverIterationLimit;
  }
  // The hard level's bounds (the joint and Cartesian limit rows) hold exactly, whatever the
  // solver's tolerance (both problems of a transition share that level, so the blend may be
  // clamped against either).
  if (problems_[slot].num_levels() > 0) {
    data_.hard_bound_correction = clamp_to_bounds(problems_[slot].level(0), data_.chi);
    if (data_.hard_bound_correction > 0.0) ++data_.hard_bound_corrections;
  }
  data_.active_hard_rows = problems_[slot].num_levels() > 0
                               ? count_rows_on_bounds(problems_[slot].level(0), data_.chi)
                               : 0;
  if (data_.active_hard_rows > 0) ++data_.active_inequality_ticks;
  return true;
}

void Controller::integrate_references() {
  tasks::TickContext& c = data_.context;
  const tasks::VariableLayout& layout = stack_.layout();
  const double dt = settings_.dt;
  data_.dq_d = data_.chi.head(layout.n);
  data_.ddq_d = (data_.dq_d - c.dq_d_prev) / dt;
  data_.q_d = c.q_d_prev + data_.dq_d * dt;
  if (layout.augmented()) {
    data_.xdot_d.setZero();
    data_.xdot_d.head(layout.m) = data_.chi.tail(layout.m);
    data_.X_Wd = tasks::integrate_pose(c.X_Wd_prev, data_.xdot_d, dt);
  } else {
    data_.xdot_d = xdot_d_classical_;
    data_.X_Wd = X_Wd_classical_;
  }
  if (!data_.q_d.allFinite() || !data_.dq_d.allFinite() || !data_.xdot_d.allFinite() ||
      !data_.X_Wd.matrix().allFinite()) {
    data_.status = TickStatus::kNonFiniteCommand;
    return;
  }
  // What the next tick's rows read as "t − Δt".
  c.ddq_d_prev = data_.ddq_d;
  c.dq_d_prev = data_.dq_d;
  c.q_d_prev = data_.q_d;
  c.xddot_d_prev = (data_.xdot_d - c.xdot_d_prev) / dt;
  c.xdot_d_prev = data_.xdot_d;
  if (layout.augmented()) c.X_Wd_prev = data_.X_Wd;
  c.chi_prev = data_.chi;
}

void Controller::supervise() {
  data_.e_q = (data_.context.q - data_.q_d).cwiseAbs().maxCoeff();
  const tasks::TickContext& c = data_.context;
  if (supervisor_.settings().expect_lag && supervisor_.behaviour() == Behaviour::kConstrained) {
    lag_.step(settings_.dt, c.H, c.m, c.g, data_.ddq_d, data_.dq_d, settings_.K_qp, settings_.K_qd,
              model_.joint_damping());
  } else {
    // In the free behaviour the person moves the arm and the reference follows it: there is
    // nothing to predict, the lag is held at zero.
    lag_.reset();
  }
  // The power the springs take in from whoever moves the arm away from q_d (the release).
  double power = 0.0;
  for (Eigen::Index i = 0; i < c.dq.size(); ++i)
    power += c.dq(i) * settings_.K_qp(i) * (c.q(i) - data_.q_d(i));
  supervisor_.set_motion(settings_.dt, power);
  if (supervisor_.update(data_.t, settings_.dt, c.q, data_.q_d, lag_.expected()))
    switch_behaviour(supervisor_.behaviour());
  data_.behaviour = supervisor_.behaviour();
  // The gravity-error estimate: identified in the windows (start, announced grasps), learned
  // while the reference moves in the constrained behaviour, frozen at rest, in the free behaviour
  // and for a while after a contact (docs/controller.md, "Gravity-error estimate").
  const GravityEstimatorSettings& ge = settings_.gravity_estimate;
  const bool constrained = supervisor_.behaviour() == Behaviour::kConstrained;
  if (!constrained ||
      supervisor_.deviation() > ge.freeze_level * supervisor_.settings().threshold) {
    gravity_freeze_left_ = ge.freeze_time;
  } else {
    gravity_freeze_left_ = std::max(0.0, gravity_freeze_left_ - settings_.dt);
  }
  const double weight = gravity_freeze_left_ > 0.0 || !ge.learn_in_motion
                            ? 0.0
                            : gravity_.motion_weight(data_.dq_d, data_.ddq_d, settings_.dt);
  // data_.tau still holds the command applied over the last period.
  gravity_.update(settings_.dt, robot_data_, c.dq, data_.tau, weight, constrained);
}

void Controller::switch_behaviour(Behaviour to) {
  for (std::size_t k = 0; k < target_tasks_.size(); ++k) {
    const int id = target_tasks_[k];
    if (to == Behaviour::kFree) {
      // While it fades out, the target pulls x_d onto the tool where it is, not on towards a
      // target the arm is blocked from (which would wind q_d up through the CLIK meanwhile).
      // Through the target's smoothing filter, so that the requested ẋ_d does not jump.
      targets_[k]->set_target(data_.context.X_Wa);
      stack_.deactivate(id);
    } else {
      // The new equilibrium is where x_d is now.
      targets_[k]->reset_target(data_.X_Wd);
      stack_.activate(id);
    }
  }
  if (yield_ != nullptr) {
    if (to == Behaviour::kFree) {
      // q_d relaxes onto q less the static offset: the joints keep carrying the unmodelled load.
      yield_->set_offset(supervisor_.offset());
      yield_->set_joint_gains(settings_.K_qp, settings_.K_qd);  // the gains in use now
      yield_->restart();
      stack_.activate(yield_task_);
    } else {
      stack_.deactivate(yield_task_);
    }
  }
}

void Controller::joint_impedance_stage() {
  const tasks::TickContext& c = data_.context;
  joint_impedance(settings_.K_qp, settings_.K_qd, data_.q_d, data_.dq_d, c.q, c.dq, c.g,
                  data_.tau_unlimited);
  data_.tau_unlimited += gravity_.torque();
  if (settings_.speed_guard_gain > 0.0) {
    const Eigen::VectorXd& dq_max = model_.limits().dq_max;
    for (Eigen::Index i = 0; i < c.dq.size(); ++i) {
      const double bound = settings_.speed_guard_fraction * dq_max(i);
      const double excess = c.dq(i) - std::clamp(c.dq(i), -bound, bound);
      data_.tau_unlimited(i) -= settings_.speed_guard_gain * settings_.K_qd(i) * excess;
    }
  }
}

void Controller::limit_output() {
  if (!data_.tau_unlimited.allFinite()) {
    data_.status = TickStatus::kNonFiniteCommand;
    return;
  }
  if (settings_.limit_torque) {
    const robot::JointLimits& limits = model_.limits();
    const TorqueLimiting limiting =
        limit_torque(data_.tau_unlimited, data_.tau_prev, limits.tau_max, limits.dtau_max,
                     settings_.dt, data_.tau);
    data_.saturated = limiting.saturated;
    data_.rate_limited = limiting.rate_limited;
    data_.tau_saturated_ticks += limiting.saturated ? 1 : 0;
    data_.rate_limited_ticks += limiting.rate_limited ? 1 : 0;
  } else {
    data_.tau = data_.tau_unlimited;
  }
  data_.tau_prev = data_.tau;
}

void Controller::brake_references() {
  const robot::JointLimits& limits = model_.limits();
  // Brake q̇_d to 0 within q̈_max and q⃛_max (a margin of 0.1 % for the rounding), integrating q_d,
  // then hold. The joint limits' viability bound left room for a stop at half these limits.
  const double dt = settings_.dt;
  for (Eigen::Index i = 0; i < data_.q_d_safe.size(); ++i) {
    const double v = tasks::braking_step(data_.dq_d_safe(i), data_.ddq_d_safe(i),
                                         kSafeBrakingFraction * limits.ddq_max(i),
                                         kSafeBrakingFraction * limits.dddq_max(i), dt);
    data_.ddq_d_safe(i) = (v - data_.dq_d_safe(i)) / dt;
    data_.dq_d_safe(i) = v;
    data_.q_d_safe(i) += v * dt;
  }
  data_.q_d = data_.q_d_safe;
  data_.dq_d = data_.dq_d_safe;
  data_.ddq_d = data_.ddq_d_safe;
  data_.xdot_d.setZero();
}

void Controller::limit_fallback_output() {
  const robot::JointLimits& limits = model_.limits();
  // A non-finite gain must not reach the motors: fall back to gravity compensation, and to the
  // previous command if even that is not finite.
  if (!data_.tau_unlimited.allFinite()) data_.tau_unlimited = data_.context.g;
  if (!data_.tau_unlimited.allFinite()) data_.tau_unlimited = data_.tau_prev;
  const TorqueLimiting limiting = limit_torque(data_.tau_unlimited, data_.tau_prev, limits.tau_max,
                                               limits.dtau_max, settings_.dt, data_.tau);
  data_.saturated = limiting.saturated;
  data_.rate_limited = limiting.rate_limited;
  data_.tau_saturated_ticks += limiting.saturated ? 1 : 0;
  data_.rate_limited_ticks += limiting.rate_limited ? 1 : 0;
  data_.tau_prev = data_.tau;
}

void Controller::enter_braking() {
  data_.braking = true;
  ++data_.braking_entries;
  data_.rest_run = 0;
  data_.brake_caught = false;
  data_.dq_rest = data_.context.dq;
  if (!data_.q_d_safe.allFinite()) data_.q_d_safe = data_.q_valid;
  if (!data_.dq_d_safe.allFinite() || !data_.ddq_d_safe.allFinite()) {
    data_.dq_d_safe.setZero();
    data_.ddq_d_safe.setZero();
  }
}

void Controller::braking_command(bool fresh) {
  data_.status = TickStatus::kBraking;
  ++data_.braking_ticks;
  brake_references();
  const tasks::TickContext& c = data_.context;
  data_.e_q = (c.q - data_.q_d).cwiseAbs().maxCoeff();
  // Joint damping and gravity from this tick's measurement: no spring towards a reference the
  // arm was pushed away from, so the torque only takes the arm's energy out.
  data_.tau_unlimited = c.g;
  data_.tau_unlimited -= settings_.K_brake.cwiseProduct(c.dq);
  // Once the arm is slow (a fresh in-range measurement), a spring holds it where it slowed: the
  // gravity model's error would otherwise sink it at Δg / K_brake and it would never come to rest.
  const robot::JointLimits& limits = model_.limits();
  const double f = settings_.brake_catch_fraction;
  const Eigen::VectorXd& dq_max = limits.dq_max;
  if (!fresh || !(f > 0.0)) {
    data_.brake_caught = false;
  } else if (!data_.brake_caught) {
    if ((data_.dq_rest.array().abs() <= f * dq_max.array()).all()) {
      data_.brake_caught = true;
      data_.q_catch = c.q.cwiseMax(limits.q_min).cwiseMin(limits.q_max);
    }
  } else if ((data_.dq_rest.array().abs() > 2.0 * f * dq_max.array()).any()) {
    data_.brake_caught = false;
  }
  if (data_.brake_caught) {
    data_.tau_unlimited += settings_.K_qp.cwiseProduct(data_.q_catch - c.q);
  }
  limit_fallback_output();
}

bool Controller::overspeed() const {
  if (!(settings_.overspeed_factor <= settings_.velocity_factor)) return false;
  const Eigen::VectorXd& dq_max = model_.limits().dq_max;
  for (Eigen::Index i = 0; i < data_.dq_bridged.size(); ++i) {
    if (std::abs(data_.dq_bridged(i)) > settings_.overspeed_factor * dq_max(i)) return true;
  }
  return false;
}

bool Controller::braking_done(Reading reading) {
  const double alpha = settings_.rest_filter_time > 0.0
                           ? std::min(1.0, settings_.dt / settings_.rest_filter_time)
                           : 1.0;
  data_.dq_rest += alpha * (data_.context.dq - data_.dq_rest);
  const bool at_rest = reading == Reading::kFresh &&
                       data_.dq_rest.cwiseAbs().maxCoeff() <= settings_.rest_speed &&
                       data_.dq_d_safe.isZero(0.0) && data_.ddq_d_safe.isZero(0.0);
  data_.rest_run = at_rest ? data_.rest_run + 1 : 0;
  return settings_.rest_ticks >= 0 && data_.rest_run > settings_.rest_ticks;
}

void Controller::leave_braking() {
  data_.braking = false;
  data_.brake_caught = false;
  ++data_.braking_exits;
  data_.rest_run = 0;
  // Back to the constrained behaviour from where the arm came to rest: the references re-anchored
  // at it (inside the ranges and the box), the targets kept (the stack's own limits bring the arm
  // back to them); from the free behaviour the targets are re-anchored too.
  const bool was_free = supervisor_.behaviour() == Behaviour::kFree;
  supervisor_.reset();
  gravity_.reanchor(robot_data_, data_.context.dq);
  gravity_freeze_left_ = settings_.gravity_estimate.freeze_time;
  anchor_references();
  if (was_free) {
    switch_behaviour(Behaviour::kConstrained);
    stack_.finish_transition();
    placement_changes_seen_ = stack_.placement_changes();
  }
  data_.behaviour = supervisor_.behaviour();
}

void Controller::enter_safe_state(TickStatus fault) {
  data_.status = fault;
  data_.fault = fault;
  data_.safe_state = true;
  data_.braking = false;
  ++data_.safe_state_entries;
  if (!data_.q_d_safe.allFinite()) data_.q_d_safe = data_.q_valid;
  if (!data_.dq_d_safe.allFinite() || !data_.ddq_d_safe.allFinite()) {
    data_.dq_d_safe.setZero();
    data_.ddq_d_safe.setZero();
  }
  const Reading reading =
      fault == TickStatus::kSolverFailed || fault == TickStatus::kNonFiniteCommand
          ? Reading::kFresh
          : Reading::kNonFinite;
  safe_state_command(reading);
}

void Controller::safe_state_command(Reading reading) {
  brake_references();
  const tasks::TickContext& c = data_.context;
  data_.e_q = (data_.q_valid - data_.q_d).cwiseAbs().maxCoeff();
  switch (reading) {
    case Reading::kFresh:
      // Joint impedance on the braking reference, from this tick's measurement.
      joint_impedance(settings_.K_qp, settings_.K_qd, data_.q_d, data_.dq_d, c.q, c.dq, c.g,
                      data_.tau_unlimited);
      break;
    case Reading::kOutOfRange:
      // Pushed beyond the plausibility range while latched: the braking law (damping only).
      data_.tau_unlimited = c.g;
      data_.tau_unlimited -= settings_.K_brake.cwiseProduct(c.dq);
      break;
    default:
      // No usable measurement (NaN, Inf, frozen, wrong size): no damping or spring can be
      // computed, and none is repeated from an old state; gravity compensation at the last
      // usable pose, reached within the torque-rate limit. (A real arm's reflex engages its
      // brakes here.)
      data_.tau_unlimited = c.g;
      break;
  }
  limit_fallback_output();
}

}  // namespace ahqp::controller
