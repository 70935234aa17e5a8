// The augmented HQP controller: the tick pipeline of DESIGN.md as named stages writing into
// ControllerData, the compliance supervisor and the joint impedance law.
#pragma once

#include <ahqp/controller/compliance_supervisor.hpp>
#include <ahqp/controller/gravity_estimator.hpp>
#include <ahqp/controller/measurement_filter.hpp>
#include <ahqp/controller/stack.hpp>
#include <ahqp/controller/tick_status.hpp>
#include <ahqp/controller/tracking_lag.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/solver/hlsp_settings.hpp>
#include <ahqp/solver/hlsp_solver.hpp>
#include <ahqp/tasks/tick_context.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace ahqp::controller {

/// The settings a tick reads afresh every time: they may change between ticks
/// (Controller::tunable()).
struct ControllerTunables {
  /// Joint stiffness K_qp (n, N·m/rad) and damping K_qd (n, N·m·s/rad); empty: the robot
  /// model's default gains (its folder's robot.yaml); a model without them is an error. A
  /// non-finite gain set between ticks latches the safe state (kNonFiniteCommand).
  Eigen::VectorXd K_qp;
  Eigen::VectorXd K_qd;
  /// A measured q more than this beyond its range (rad) is out of range.
  double position_margin = 0.1;
  /// A measured |q̇_i| above this multiple of q̇_max,i is out of range.
  double velocity_factor = 2.0;
  bool limit_torque = true;  ///< saturate τ to τ_max and its change to τ̇_max (counting both)
  /// A measurement that repeats the previous one bit for bit while the arm moves (|q̇| > 0) is
  /// stale (a moving joint's encoder never repeats): up to this many consecutive ticks are bridged;
  /// later repeats are used as read. Bridged, the arm is taken to follow its reference with the
  /// lag it had at the last fresh measurement: q ← q_d(t−Δt) + (q − q_d)_fresh, the same for q̇
  /// (the impedance law's error terms then hold still instead of winding up as if the arm had
  /// stopped or coasted); in the braking mode and the safe state, where no reference leads the
  /// arm, by extrapolating the last fresh measurement, q ← q + q̇ Δt.
  int max_bridged_ticks = 20;
  /// The braking mode (a finite measurement beyond the plausibility range: the arm was pushed
  /// hard): τ = g(q) − K_brake q̇ from each tick's fresh q, q̇ (n, N·m·s/rad); empty: K_qd.
  Eigen::VectorXd K_brake;
  /// The braking mode ends (the references re-anchored at the arm, the constrained behaviour) once
  /// the measurement is in the plausibility range and the arm at rest: every |q̇_i|, low-passed
  /// over rest_filter_time (s) against measurement noise, at most rest_speed (rad/s), for
  /// rest_ticks consecutive ticks. rest_ticks < 0 never ends it (only reset() does).
  double rest_speed = 0.05;
  /// The speed guard of the normal ticks: a measured |q̇_i| beyond speed_guard_fraction q̇_max,i
  /// adds the damping speed_guard_gain K_qd,i on the excess (the impedance law has no
  /// feed-forward: an arm catching up with its reference overshoots it, and a real arm's joint
  /// velocity reflex fires at q̇_max). 0 gain: off.
  double speed_guard_fraction = 0.97;
  double speed_guard_gain = 3.0;
  /// A fresh, in-range measurement with |q̇_i| above overspeed_factor q̇_max,i enters the braking
  /// mode too: the arm is not following its reference (a push, a collision). The impedance's
  /// spring would otherwise close the gap the disturbance opened at more than q̇_max, torque-rate
  /// limited and saturated for hundreds of ticks (soak, issue 11); braked to rest, the references
  /// are re-anchored at the arm, so there is no gap left to close. Must lie in [1,
  /// velocity_factor]; above velocity_factor it is off. Tracking a reference at q̇_max overshoots it
  /// by up to 4 % (no feed-forward), hence the margin.
  double overspeed_factor = 1.05;
  double rest_filter_time = 0.02;
  int rest_ticks = 50;
  /// The braking mode catches a slow arm: once every low-passed |q̇_i| is at most
  /// brake_catch_fraction q̇_max,i with a fresh in-range measurement, the joint spring K_qp holds
  /// it where it is (q_c = q̂ of that tick, clamped into the ranges): τ = g(q) + K_qp (q_c − q)
  /// − K_brake q̇. Damping alone lets an arm whose gravity model is wrong sink at Δg / K_brake
  /// for ever (masses x0.5 after a 250 N push: joint 4 at 0.17 rad/s, never at rest, so the mode
  /// never ended). Released (damping only) while a joint is faster than twice that or the
  /// measurement leaves the range. In [0, 0.5]; 0: off.
  double brake_catch_fraction = 0.25;
  /// s: time constant T of the joint-position estimate the references and the supervisor are
  /// computed from (MeasurementFilter: the measured q̇ carries the motion, the measured q corrects
  /// its drift; no lag for a motion the velocity measures). 0: the measured q as read.
  double measurement_filter_time = 0.02;
};

/// Structural settings (fixed at construction: the controller copies them into its parts) and
/// the tunable ones (ControllerTunables, live).
struct ControllerSettings : ControllerTunables {
  double dt = 1e-3;  ///< control period (s)
  /// Controlled frame (robot frame id); -1 uses the model's tool frame.
  int frame = -1;
  SupervisorSettings supervisor;
  /// The gravity-error estimate added to g(q) in (5) (docs/controller.md, "Gravity-error
  /// estimate"); enabled by default.
  GravityEstimatorSettings gravity_estimate;
  solver::HlspSettings solver;

  /// Checks everything for n joints (empty gains pass: the Controller takes the model's).
  ControllerError validate(int n);
};

/// Everything a tick writes. Sized at construction.
struct ControllerData {
  tasks::TickContext context;  ///< what the rows read (measured state, model, previous refs)

  // References produced by this tick (the paper's q_d, q̇_d, x_d, ẋ_d).
  Eigen::VectorXd q_d, dq_d, ddq_d;
  Eigen::Isometry3d X_Wd = Eigen::Isometry3d::Identity();
  tasks::Vector6d xdot_d = tasks::Vector6d::Zero();
  Eigen::VectorXd chi;  ///< the (blended) solution χ

  Eigen::VectorXd tau_unlimited;  ///< τ of (5) before saturation and rate limiting
  Eigen::VectorXd tau;            ///< the command sent to the robot
  double e_q = 0.0;               ///< ‖q − q_d‖∞ of this tick
  Behaviour behaviour = Behaviour::kConstrained;

  TickStatus status = TickStatus::kOk;
  TickStatus fault = TickStatus::kOk;  ///< the fault that latched the safe state, or kOk
  bool safe_state = false;
  /// The braking mode (not latched; TickStatus::kBraking): entered by a finite measurement beyond
  /// the plausibility range, left by itself once the arm is in range and at rest.
  bool braking = false;
  bool saturated = false, rate_limited = false;  ///< this tick

  // Counters since reset().
  long ticks = 0;
  long tau_saturated_ticks = 0;
  long rate_limited_ticks = 0;
  long active_inequality_ticks = 0;  ///< ticks with active_hard_rows > 0
  long safe_state_entries = 0;
  long braking_entries = 0;  ///< times the braking mode began
  long braking_exits = 0;    ///< times it ended by itself (arm in range and at rest)
  long braking_ticks = 0;    ///< ticks spent in it
  long bridged_ticks = 0;    ///< stale measurements replaced by the extrapolation
  double t = 0.0;            ///< time since reset (s)

  // Solver report of this tick.
  solver::HlspStatus solver_status = solver::HlspStatus::kOptimal;
  double solve_us = 0.0;  ///< sum over the problems solved this tick
  int solver_iterations = 0;
  bool in_transition = false;
  /// During a transition: the levels of the requested problem not solved again but taken from
  /// the solve of the one in use (the levels above the changed one; 0 outside a transition).
  int shared_levels = 0;
  /// Inequality and bound rows of the hard level (level 0) on one of their bounds at χ.
  int active_hard_rows = 0;
  /// χ is clamped into the hard level's bound rows after the solve (they hold exactly, not to the
  /// solver's tolerance): this tick's largest correction, and the ticks that needed one.
  double hard_bound_correction = 0.0;
  long hard_bound_corrections = 0;

  // Internal (the last finite measurement and safe reference).
  Eigen::VectorXd q_valid, dq_valid, q_d_safe, tau_prev, chi_other;
  /// The safe state's braking reference: q̇_d, q̈_d of the last completed tick at the latch, then
  /// of each braking tick (with q_d_safe), until both are 0.
  Eigen::VectorXd dq_d_safe, ddq_d_safe;
  /// The previous raw measurement (to recognise a repeat), and the state used in its place.
  Eigen::VectorXd q_read_prev, dq_read_prev, q_bridged, dq_bridged;
  /// The last fresh measurement's lag behind the reference, q − q_d(t−Δt) and q̇ − q̇_d(t−Δt).
  Eigen::VectorXd q_lag_fresh, dq_lag_fresh;
  int stale_run = 0;  ///< consecutive repeats so far
  /// The braking mode's low-passed measured q̇ and its consecutive at-rest ticks.
  Eigen::VectorXd dq_rest;
  int rest_run = 0;
  /// The braking mode's catch (ControllerSettings::brake_catch_fraction): engaged, and where.
  bool brake_caught = false;
  Eigen::VectorXd q_catch;
};

/// The controller. Only the constructor and reset() allocate; tick() never allocates, throws,
/// locks or prints.
class Controller {
 public:
  /// Takes the stack (finalised here). Throws std::invalid_argument for bad settings or a stack
  /// whose layout does not match the model.
  Controller(const robot::RobotModel& model, Stack stack, ControllerSettings settings = {});

  /// Re-anchors at the measured state: q_d = q, q̇_d = 0, x_d = x_a, τ_prev = g(q); clears the safe
  /// state, the braking mode, the transition and the supervisor. A start state outside the joint
  /// ranges or the stack's Cartesian box is brought inside: q_d is q clamped into [q_min, q_max]
  /// and x_d is x_a with its position clamped into the box, so no commanded limit is exceeded and
  /// the joint impedance and the CLIK move the arm in within the torque and rate limits. Call
  /// before the first tick. Never allocates.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q,
             const Eigen::Ref<const Eigen::VectorXd>& dq);

  /// One control tick from the measured q, q̇ (n each). Writes data(); returns data().status.
  TickStatus tick(const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& dq);

  /// Classical layout only: the externally planned x_d(t), ẋ_d(t) used by the next ticks.
  ControllerError set_cartesian_reference(const Eigen::Isometry3d& X_Wd,
                                          const tasks::Vector6d& xdot_d);

  /// Sets the payload (enters g, H, m from the next tick: the gravity term of (5) and (19)).
  /// With ramp_time > 0 (s) the model's payload moves there from the one in use over that time,
  /// a step per tick (robot::interpolate), so that the gravity torque of a grasped object enters
  /// τ gradually instead of as a step the output's rate limit would have to spread (a new call
  /// during a ramp starts from where the ramp is). reset() completes a ramp at once. Returns the
  /// payload's validation error, or bad_ramp_time, and then changes nothing. Never allocates.
  robot::PayloadError set_payload(const robot::Payload& payload, double ramp_time = 0.0);

  /// The tasks the supervisor fades out in the free behaviour (default: every TargetTask in the
  /// stack) and the one it fades in (default: the stack's YieldTask, if any; -1: none). Setup
  /// only. Throws std::invalid_argument naming the id when an id is not a task of that kind
  /// (Stack::target_task(), Stack::yield_task()); nothing changes then.
  void set_supervised_tasks(std::vector<int> target_tasks, int yield_task);

  const ControllerData& data() const { return data_; }
  Stack& stack() { return stack_; }
  const Stack& stack() const { return stack_; }
  ComplianceSupervisor& supervisor() { return supervisor_; }
  const ComplianceSupervisor& supervisor() const { return supervisor_; }
  /// The gravity-error estimate Δĝ(q) that (5) adds to the model's g(q).
  GravityEstimator& gravity_estimate() { return gravity_; }
  const GravityEstimator& gravity_estimate() const { return gravity_; }
  /// The settings in use. Read-only: dt, frame, supervisor and solver were copied into the
  /// controller's parts at construction; change the supervisor's through supervisor() and the
  /// tunable settings through tunable().
  const ControllerSettings& settings() const { return settings_; }
  /// The tunable settings (gains, measurement checks, torque limiting), read by every tick. Keep
  /// the gains' size n (resizing allocates); a non-finite gain latches the safe state.
  ControllerTunables& tunable() { return settings_; }
  const robot::RobotModel& model() const { return model_; }
  const robot::RobotData& robot_data() const { return robot_data_; }
  /// The problem of the placement in use, as assembled by the last tick.
  const solver::HlspProblem& problem() const;
  const solver::HlspResult& result() const;
  /// During a transition: the problem of the requested placement, and its solve's result.
  const solver::HlspProblem& requested_problem() const;
  const solver::HlspResult& requested_result() const;

 private:
  /// One tick of the payload ramp (set_payload), if one is in progress.
  void step_payload_ramp();
  /// The model at the measured (q, q̇) and the context rows read from it: x_a, J, H, m, g.
  void load_measured_state(const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& dq);
  // The stages of one tick, in order (DESIGN.md).
  bool assemble();
  bool solve();
  void integrate_references();
  void supervise();
  void joint_impedance_stage();
  void limit_output();

  /// What read_measurement() (the model-update stage) found in a measurement (the model is loaded
  /// for kFresh, kOutOfRange).
  enum class Reading { kFresh, kOutOfRange, kNonFinite, kWrongSize, kFrozen };
  Reading read_measurement(const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& dq);
  /// The references and anchors at the measured state in the context (reset() and the end of
  /// the braking mode): q_d = q clamped into the ranges, x_d = x_a clamped into the box.
  void anchor_references();
  /// The braking references: q̇_d brakes to 0 within q̈_max, q⃛_max, q_d integrates it.
  void brake_references();
  /// The output stage shared by the safe state and the braking mode.
  void limit_fallback_output();
  void enter_braking();
  void braking_command(bool fresh = false);
  /// A fresh measurement beyond overspeed_factor q̇_max on some joint.
  bool overspeed() const;
  /// True once the braking mode may end (in range, at rest for rest_ticks).
  bool braking_done(Reading reading);
  void leave_braking();
  void enter_safe_state(TickStatus fault);
  void safe_state_command(Reading reading);
  void switch_behaviour(Behaviour to);

  const robot::RobotModel& model_;
  robot::RobotData robot_data_;
  Stack stack_;
  ControllerSettings settings_;
  ComplianceSupervisor supervisor_;
  MeasurementFilter measurement_filter_;  // q̂ for the rows, the supervisor and (5)
  TrackingLag lag_;                   // the q − q_d the reference motion explains (supervisor)
  GravityEstimator gravity_;          // Δĝ(q): the model's gravity error (payload, masses)
  double gravity_freeze_left_ = 0.0;  // s of the estimate's freeze after a contact
  std::vector<solver::HlspProblem> problems_;  // two: the placement in use and the requested one
  std::vector<solver::HlspSolver> solvers_;
  int slot_ = 0;  // index of the placement in use in problems_/solvers_
  // The payload ramp of set_payload: from, to, progress in [0, 1] (1: none), duration (s).
  robot::Payload payload_from_, payload_to_;
  double payload_progress_ = 1.0;
  double payload_ramp_time_ = 0.0;
  long placement_changes_seen_ = 0;
  int frame_;
  std::vector<int> target_tasks_;
  std::vector<tasks::TargetTask*> targets_;  // the same tasks, checked (set_supervised_tasks)
  int yield_task_ = -1;
  tasks::YieldTask* yield_ = nullptr;
  // The Cartesian limits constraints (x_d anchored into their box at reset).
  std::vector<const tasks::CartesianLimitsConstraint*> boxes_;
  ControllerData data_;
  Eigen::Isometry3d X_Wd_classical_ = Eigen::Isometry3d::Identity();
  tasks::Vector6d xdot_d_classical_ = tasks::Vector6d::Zero();
};

}  // namespace ahqp::controller
