// The compliance supervisor: switches between the constrained and the free behaviour from the
// joint error e_q = ‖q − q_d‖∞ with a threshold, a hysteresis and dwell times (Section V-A), judged
// against the static offset that an unmodelled load or friction holds at rest.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <string_view>
#include <vector>

namespace ahqp::controller {

enum class Behaviour {
  kConstrained = 0,  ///< the target task(s) bind x_d: short disturbances are rejected
  kFree,             ///< the target task(s) are faded out: x_d yields to a steady push
};

std::string_view to_string(Behaviour behaviour);

/// Defaults and their derivation: docs/controller.md, "Compliance supervisor".
struct SupervisorSettings {
  bool enabled = true;
  double threshold = 0.012;  ///< rad: e_q above this for dwell_on → free
  double release = 0.004;    ///< rad (< threshold): e_q below this for dwell_off → constrained
  double dwell_on = 0.25;    ///< s
  double dwell_off = 0.4;    ///< s
  /// s: time constant of the static-offset estimate o (the part of q − q_d that the joint springs
  /// hold against an unmodelled load or friction), learned at rest in the constrained behaviour;
  /// 0 (default since the gravity-error estimate, docs/controller.md): no estimate (o = 0, e_q
  /// judged as it is). It learns a slow pull as well (issue 12.3).
  double offset_time = 0.0;
  /// rad/s: "at rest" means every |d(q − q_d)/dt| below this (from a 0.1 s low-pass) and the
  /// deviation below the threshold.
  double rest_rate = 0.002;
  double offset_limit = 0.01;  ///< rad: |o_i − o_id,i| is capped at this
  /// s: identification window after reset() and after identify() (an announced payload change):
  /// nobody touches the arm, the offset follows q − q_d − l with time constant identify_tau
  /// whether at rest or not, up to identify_limit, and the supervisor does not switch. What it
  /// learned (o_id) is the centre of the later, at-rest learning. 0 (default): no window; 0.5 s
  /// absorbs an unknown 3 kg payload held from the start (docs/controller.md).
  double identify_time = 0.0;
  double identify_tau = 0.08;    ///< s
  double identify_limit = 0.06;  ///< rad: |o_id,i| is capped at this (3 kg at 0.6 m: ≈ 30 mrad)
  /// Judge q − q_d against the lag the reference's own motion explains (TrackingLag: the joint
  /// impedance law against the arm's inertia and joint damping), so a fast reach is not taken for
  /// a push. The controller feeds the prediction in the constrained behaviour.
  bool expect_lag = true;
  /// N·m: the dry friction a joint may hold at rest or meet in motion without anyone touching it.
  /// The controller weighs a joint whose threshold torque (threshold × its reference stiffness)
  /// is below friction_torque / 0.8 so that friction alone uses at most 80 % of it (on the Panda:
  /// joint 7, 0.6 → 1.25 N·m). 0: no such weighting.
  double friction_torque = 1.0;
  /// W: the free behaviour ends only once nobody drives the arm: the power the joint springs
  /// take in, q̇ᵀ K_qp (q − q_d) (set_motion(), low-passed over 0.2 s), below this. A person
  /// dragging the arm does positive work on it (q leads q_d); the arm settling onto its reference
  /// on its own does none. A person still pulling slowly is not let go of (issue 12.3).
  /// inf (default): the deviation alone decides; the free behaviour creeps on its own at about
  /// 1 mm/s (1–3 mW) and a gravity residual drives it like a person would, so on by default it
  /// kept lift free after the release (docs/controller.md, "Slow pulls").
  double release_power = std::numeric_limits<double>::infinity();
  /// True when the thresholds are finite, 0 ≤ release < threshold, the dwells ≥ 0,
  /// offset_time, rest_rate and offset_limit ≥ 0.
  bool valid() const;
};

/// A switch, with its time (s since the controller's reset) and the e_q that triggered it.
struct SwitchEvent {
  double t = 0.0;
  Behaviour to = Behaviour::kConstrained;
  double e_q = 0.0;
};

/// Holds the behaviour and the switch history (a ring of `max_events`, sized at construction).
class ComplianceSupervisor {
 public:
  /// num_joints sizes the offset estimate (0: only the scalar update() is usable).
  explicit ComplianceSupervisor(const SupervisorSettings& settings = {}, int max_events = 256,
                                int num_joints = 0);

  /// Advances by dt with the tick's e_q at time t; returns true when the behaviour switched.
  /// Never allocates.
  bool update(double t, double dt, double e_q);
  /// Advances by dt with the measured q and the reference q_d (num_joints entries): the
  /// deviation ‖(q − q_d) − o‖∞ from the static offset o drives the scalar update(), and o
  /// follows q − q_d with time constant offset_time while the robot is at rest in the
  /// constrained behaviour (q − q_d changes slower than rest_rate, the deviation is below the
  /// threshold); o is frozen while q − q_d grows, during a dwell and in the free behaviour.
  /// Never allocates.
  bool update(double t, double dt, const Eigen::Ref<const Eigen::VectorXd>& q,
              const Eigen::Ref<const Eigen::VectorXd>& q_d);
  /// The same with the expected q − q_d of the reference motion (TrackingLag::expected()): the
  /// deviation is ‖(q − q_d) − expected − o‖∞ and the offset learns (q − q_d) − expected.
  bool update(double t, double dt, const Eigen::Ref<const Eigen::VectorXd>& q,
              const Eigen::Ref<const Eigen::VectorXd>& q_d,
              const Eigen::Ref<const Eigen::VectorXd>& expected);
  /// Back to constrained with the dwell timers and the offset cleared and the history kept;
  /// starts an identification window.
  void reset();
  /// The power the person puts into the joint springs this tick (W); low-passed for the release.
  void set_motion(double dt, double power);
  /// The low-passed power of set_motion().
  double motion() const { return motion_; }
  /// Starts an identification window (an announced grasp or payload change; the caller vouches
  /// that nobody touches the arm meanwhile). Ignored in the free behaviour.
  void identify();
  /// True while an identification window runs.
  bool identifying() const { return identify_left_ > 0.0; }

  /// Judges joint i's error at weight w_i = K_qp,i / K_ref,i (num_joints entries, finite, ≥ 0):
  /// the deviation, the rest rate and the offset cap are then in radians of the reference
  /// stiffness, i.e. the estimated external torque K_qp,i (q − q_d − l − o)_i divided by K_ref,i,
  /// so a stiffer robot needs the same torque (not a larger one) to switch. Default: all 1.
  /// Returns false (and changes nothing) for a wrong size or a negative or non-finite weight.
  bool set_joint_weights(const Eigen::Ref<const Eigen::VectorXd>& weights);
  const Eigen::VectorXd& joint_weights() const { return weights_; }

  /// The static offset o of q − q_d in rad (zero without update(t, dt, q, q_d)).
  const Eigen::VectorXd& offset() const { return offset_joint_; }
  /// The last deviation ‖(q − q_d) − expected − o‖∞ of update(t, dt, q, q_d[, expected]).
  double deviation() const { return deviation_; }

  Behaviour behaviour() const { return behaviour_; }
  /// Switches since construction (may exceed the ring's size; the oldest are overwritten).
  int num_events() const { return num_events_; }
  /// Event k (0: the oldest kept). k < min(num_events(), max_events).
  const SwitchEvent& event(int k) const;
  int max_events() const { return static_cast<int>(events_.size()); }

  SupervisorSettings& settings() { return settings_; }
  const SupervisorSettings& settings() const { return settings_; }

 private:
  void update_offset_joint();  // offset_joint_ = offset_ / w

  SupervisorSettings settings_;
  Behaviour behaviour_ = Behaviour::kConstrained;
  double above_time_ = 0.0;  // time e_q has stayed above the threshold
  double below_time_ = 0.0;  // time e_q has stayed below the release level
  std::vector<SwitchEvent> events_;
  int num_events_ = 0;
  Eigen::VectorXd error_;   // q − q_d − expected of the last tick
  Eigen::VectorXd none_;    // a zero expected lag
  Eigen::VectorXd smooth_;  // error_ through a 0.1 s low-pass (its lag measures the rate)
  Eigen::VectorXd offset_;  // the static offset o, weighted (radians of the reference stiffness)
  Eigen::VectorXd offset_joint_;  // o in rad
  Eigen::VectorXd weights_;       // w = K_qp / K_ref
  Eigen::VectorXd base_;          // o_id, weighted: the identified centre of the offset
  double identify_left_ = 0.0;    // s left of the identification window
  double deviation_ = 0.0;
  double motion_ = 0.0;  // low-passed power into the springs (W)
};

}  // namespace ahqp::controller
