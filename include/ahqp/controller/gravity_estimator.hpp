// The gravity-error estimate (issue 12.4): what the controller's model gets wrong about gravity
// (an unknown payload, link masses off), learned as the mass and first moment of each joint's body,
// so that the estimate rotates with the arm's configuration as gravity does and can never follow a
// force that builds up while the arm stands still (a person's slow pull). docs/controller.md,
// "Gravity-error estimate".
#pragma once

#include <ahqp/robot/robot_model.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <vector>

namespace ahqp::controller {

/// Defaults and their derivation: docs/controller.md, "Gravity-error estimate".
struct GravityEstimatorSettings {
  bool enabled = true;
  /// 1/s: bandwidth K_o of the momentum observer whose output is the torque the model leaves
  /// unexplained (the observation of the gravity error).
  double observer_gain = 50.0;
  /// s: identification window after reset() and after identify() (an announced grasp): the
  /// caller vouches that nobody touches the arm; the estimate follows the observation with
  /// forgetting time identify_forget.
  double identify_time = 0.25;
  double identify_forget = 0.02;  ///< s
  /// Also a window at every Controller::set_payload() (an announced grasp or release). Off by
  /// default: in box-filling the arm grasps items it presses against the table and the container,
  /// and the window learned that contact as load (an item was lost).
  bool identify_at_grasp = false;
  /// Outside the windows the estimate may learn while the reference moves (never at rest), one
  /// observation of full weight per learn_distance (rad) of travel (‖Δq_d‖∞). On by default with
  /// 0.05 rad: with it off, lift with friction and masses ×1.2 lifts 69.6 mm (< 70); with
  /// 0.01 rad the person who grasps during reach-interrupted's reach was partly learned and the
  /// switch's reference jump reached the jerk step (docs/controller.md).
  bool learn_in_motion = true;
  double learn_distance = 0.05;
  /// rad/s²: observations during the reference's acceleration are weighed down by
  /// 1 / (1 + ‖q̈_d‖∞ / learn_acceleration) (the inertia errors show in the observer then).
  double learn_acceleration = 1.0;
  /// rad/s: no observation while ‖q̇_d‖∞ is below this (the reference barely moves: a settling
  /// reach's null-space creep, when a person grasps at the end of a reach). 0 (default): off; at
  /// 0.1 the person is no longer learned, but the joint yield then holds more at the end of the
  /// perturbed lifts (docs/controller.md, "Gravity-error estimate").
  double learn_speed = 0.0;
  double noise = 0.5;  ///< N·m: standard deviation of one observation
  /// Prior (the bound of the errors absorbed): each body's mass may be off by mass_fraction of
  /// its own; the last body carries an unknown payload up to payload_mass (kg) with its centre
  /// of mass up to payload_reach (m) from that body's origin along the last joint's axis and
  /// payload_offset (m) off it.
  double mass_fraction = 0.5;
  double payload_mass = 3.0;
  double payload_reach = 0.25;
  double payload_offset = 0.03;
  /// N·m: dry friction each joint may meet in motion. The part of an observation within ±this
  /// of the prediction is not learned (a dead zone): friction is never taken for gravity.
  double friction_torque = 1.0;
  /// |Δĝ_i| is clamped at limit_fraction τ_max,i (a wrong estimate can never command more).
  double limit_fraction = 0.5;
  /// Frozen during interaction and after contact: no learning in the free behaviour, nor for
  /// freeze_time (s) after the supervisor's deviation exceeded freeze_level × its threshold, nor
  /// for freeze_time after a transient (below).
  double freeze_level = 0.5;
  double freeze_time = 1.0;
  /// s: outside the windows an observation is learned learn_delay after it was made, and only
  /// the part of its innovation z − Y θ that persisted, with the same sign, over that delay (per
  /// joint the smallest magnitude seen since): a push, a bump or a grasp shorter than learn_delay
  /// is never learned. Besides, a transient drops the observations in the delay line and holds
  /// the learning for freeze_time: the innovation changed over learn_delay by more than
  /// transient_sigma standard deviations of what the configuration's change explains
  /// (ΔY P ΔYᵀ, the observation noise) plus twice friction_torque (a reversal). 0: off (learned
  /// at once, no gate). At most kMaxLearnDelay.
  double learn_delay = 0.15;
  static constexpr double kMaxLearnDelay = 1.0;  ///< s
  double transient_sigma = 3.0;
  /// True when every field is finite and in range.
  bool valid() const;
};

/// θ (4 per joint body: δm, δ(m c) in the body's frame), its covariance P (prior: the settings'
/// bounds) and the momentum observer. Sized at construction; update() never allocates.
class GravityEstimator {
 public:
  /// `dt` (s): the control period, which sizes the transient gate's delay line.
  explicit GravityEstimator(const robot::RobotModel& model,
                            const GravityEstimatorSettings& settings = {}, double dt = 1e-3);

  /// θ = 0, P = the prior, the observer anchored at p = H q̇ (from the data's last update), and
  /// an identification window.
  void reset(const robot::RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& dq);
  /// The observer starts again from the measured state (after the braking mode, whose ticks it
  /// did not see); θ is kept.
  void reanchor(const robot::RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& dq);
  /// Starts (or extends) an identification window of `duration` s (default identify_time).
  void identify(double duration = -1.0);
  bool identifying() const { return window_left_ > 0.0; }
  /// Transients seen since reset() (the gate's holds).
  long transients() const { return transients_; }

  /// One tick at the data's last update (q, q̇): the observer with the torque applied over the
  /// last period, then θ from its observation with `weight` (0: no learning; a window overrides
  /// it with 1 and forgetting; `allow_window` false pauses the window). Returns Δĝ(q).
  const Eigen::VectorXd& update(double dt, const robot::RobotData& data,
                                const Eigen::Ref<const Eigen::VectorXd>& dq,
                                const Eigen::Ref<const Eigen::VectorXd>& tau_applied, double weight,
                                bool allow_window = true);
  /// The learning weight of a reference step: ‖Δq_d‖∞ / learn_distance, weighed down by the
  /// reference's acceleration.
  double motion_weight(const Eigen::Ref<const Eigen::VectorXd>& dq_d,
                       const Eigen::Ref<const Eigen::VectorXd>& ddq_d, double dt) const;

  /// Δĝ(q) = Y(q) θ, clamped (N·m), at the last update: what the gravity term of (5) adds.
  const Eigen::VectorXd& torque() const { return torque_; }
  /// The observer's unexplained torque r (N·m): the model's gravity minus the true one, plus
  /// friction and external torques; −r is what θ learns from.
  const Eigen::VectorXd& residual() const { return r_; }
  const Eigen::VectorXd& parameters() const { return theta_; }
  const Eigen::MatrixXd& covariance() const { return P_; }
  /// Y(q) (n × 4n) at the data's last update: Δg = Y θ for the bodies' mass and first-moment
  /// errors (gravity along −z of W, 9.81 m/s²).
  void regressor(const robot::RobotData& data, Eigen::Ref<Eigen::MatrixXd> Y) const;

  GravityEstimatorSettings& settings() { return settings_; }
  const GravityEstimatorSettings& settings() const { return settings_; }

 private:
  void learn(const Eigen::Ref<const Eigen::MatrixXd>& Y, const Eigen::Ref<const Eigen::VectorXd>& z,
             double weight, double forget_fraction);
  void clear_delay_line();
  // True when the innovation changed over the delay line by more than its configuration explains.
  bool transient(const Eigen::Ref<const Eigen::MatrixXd>& Y_old,
                 const Eigen::Ref<const Eigen::VectorXd>& z_old);

  const robot::RobotModel& model_;
  GravityEstimatorSettings settings_;
  int n_;
  Eigen::VectorXd prior_;                     // the mass variances (entries 4k) of P0
  std::vector<Eigen::Matrix3d> prior_block_;  // the first moments' covariance per body
  Eigen::MatrixXd P0_;                        // the prior covariance
  Eigen::VectorXd theta_;
  Eigen::MatrixXd P_;
  Eigen::MatrixXd Y_, J_, PYt_, S_, gain_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd z_, innovation_, torque_, limit_;
  // Momentum observer.
  std::vector<int> frames_;  // the joint bodies' frame ids
  Eigen::VectorXd dead_;     // the friction dead zone per joint
  Eigen::VectorXd r_, integral_, p_;
  Eigen::MatrixXd H_prev_;
  bool anchored_ = false;
  double window_left_ = 0.0;
  // The transient gate's delay line: Y, z and the weight of the last `delay_` ticks.
  int delay_ = 0, head_ = 0, filled_ = 0;
  Eigen::MatrixXd line_Y_, line_z_, line_nu_, dY_, dYP_;
  Eigen::VectorXd line_w_, change_, nu_, persisted_;
  double hold_left_ = 0.0;
  long transients_ = 0;
};

}  // namespace ahqp::controller
