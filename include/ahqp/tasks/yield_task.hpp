// The yielding task of the free behaviour: the joint reference follows the person, so the joint
// error accumulated against a steady push, hence the torque the person feels, decays.
#pragma once

#include <ahqp/tasks/task.hpp>

#include <Eigen/Cholesky>

namespace ahqp::tasks {

/// The Cartesian admittance of the free behaviour (docs/controller.md, "Light guidance").
/// Speeds as a function of the estimated wrench's norm, for the force (linear part) and the
/// moment (angular part) separately, along the wrench's own direction:
///   |F| ≤ knee_force:  v = knee_speed · (|F| / knee_force)²   (a heavy hold: small residual
///                      wrenches, model error and contact chatter, barely move the tool)
///   |F| > knee_force:  v = knee_speed + (|F| − knee_force) / damping.
/// The velocity then goes through max_speed, and differs from the tool velocity of the last
/// command (J q̇_d(t−Δt)) by at most max_acceleration·Δt, so that a steady pull does not make ẋ_d
/// jump (nor the torque hit its rate limit), also when the stack's fade ends.
struct YieldSettings {
  /// On: the admittance below drives the range of J, K_y the null space. Off: the joint yield
  /// q̇_d = K_y (q − o − q_d) alone (the behaviour before issue 12.1). Off by default: with the
  /// gravity-error estimate learning in motion, the admittance follows what the estimate learned
  /// of a person's push (reach-interrupted: 61 mm of sink after the release; with the estimate's
  /// freeze_level at 0.2 instead of 0.5 it holds, but the switch then rides the jerk limit), a
  /// ×1.5 mass lift reaches 66 mm and the stiff wall creeps at 1.8 mm/s (docs/controller.md).
  bool cartesian = false;
  double damping = 40.0;     ///< N·s/m above the knee (what a person guiding the tool feels)
  double knee_force = 5.0;   ///< N (about the supervisor's release level at the tool)
  double knee_speed = 0.02;  ///< m/s at the knee (below it the damping is knee_force/knee_speed)
  double angular_damping = 4.0;      ///< N·m·s/rad above the knee
  double knee_moment = 0.5;          ///< N·m
  double knee_angular_speed = 0.02;  ///< rad/s
  double max_speed = 0.5;            ///< m/s, the admittance's speed limit (norm, direction kept)
  double max_angular_speed = 1.0;    ///< rad/s
  double max_acceleration = 2.0;     ///< m/s², of the admittance's velocity (norm of its change)
  double max_angular_acceleration = 4.0;  ///< rad/s²
  double filter_time = 0.02;              ///< s, first-order low-pass of the wrench estimate
  double pseudo_inverse_damping = 1e-2;   ///< λ of J⁺ = Jᵀ (J Jᵀ + λ² I)⁻¹ (m, rad)

  /// The first problem found, naming the field; empty when valid.
  std::string validate() const;
};

/// [I Δt  0] χ = Δt q̇_y, n rows. Without joint gains (set_joint_gains) or with
/// `cartesian` off, q̇_y = K_y (q_a − o − q_d(t−Δt)): q_d relaxes toward the measured q less the
/// static offset o with time constant 1/K_y. With them (the controller hands them over), the
/// range of J follows a Cartesian admittance driven by the wrench the joint springs hold:
///   τ̂ = K_qp (q − q_d − o) + K_qd (q̇ − q̇_d),  F̂ = (J Jᵀ + λ² I)⁻¹ J τ̂ (low-passed),
///   q̇_y = e + J⁺ (v(F̂) − J e),  e = K_y (q − o − q_d),
/// so the tool moves along the estimated wrench at the YieldSettings speeds and the null space of
/// J relaxes as before. o (default 0) is the part of q − q_d that held an unmodelled load (mass
/// mismatch, friction) at rest before the free behaviour began (ComplianceSupervisor::offset()):
/// keeping it, the joints go on carrying that load, and the person does not hold the model's
/// error. Not in the paper: with the CLIK (10) and the regularisation (11) alone the offset
/// q − q_d built up in the constrained behaviour has no row that reduces it (the CLIK's feedback
/// is on x_a, not on the kinematics of q_d), so the supervisor swaps the target task for this one
/// (docs/controller.md).
class YieldTask final : public Task {
 public:
  using Task::as_yield;  // and its const form
  YieldTask* as_yield() override { return this; }
  explicit YieldTask(double K_y = 5.0, std::string name = "yield")
      : Task(std::move(name)), K_y_(K_y) {}

  RowCounts row_counts(const VariableLayout& layout) const override;
  void advance(const TickContext& context) override;
  void write(const TickContext& context, TaskRows& rows) const override;

  double gain() const { return K_y_; }
  void set_gain(double K_y) { K_y_ = K_y; }

  const YieldSettings& settings() const { return settings_; }
  /// Throws std::invalid_argument with validate()'s message when invalid. Setup.
  void set_settings(const YieldSettings& settings);

  /// Sets o (n entries, or empty for 0). Allocates only when the size changes: size it at setup.
  void set_offset(const Eigen::Ref<const Eigen::VectorXd>& offset) { offset_ = offset; }
  const Eigen::VectorXd& offset() const { return offset_; }

  /// The joint impedance's gains (n entries each; empty: the joint yield only). Allocates only
  /// when the size changes: the controller sizes them at setup and refreshes them at a switch.
  void set_joint_gains(const Eigen::Ref<const Eigen::VectorXd>& K_qp,
                       const Eigen::Ref<const Eigen::VectorXd>& K_qd) {
    K_qp_ = K_qp;
    K_qd_ = K_qd;
  }

  /// The low-passed wrench estimate F̂ (N; N·m about the controlled frame's origin, in W; the
  /// angular part is zero for m = 3) of the last advance().
  const Vector6d& wrench() const { return wrench_; }
  /// The admittance's velocity of the last advance(): v(F̂) through the speed and acceleration
  /// limits (m/s; rad/s).
  const Vector6d& admittance_velocity() const { return velocity_; }

  /// Forgets the wrench filter's state: the next advance() starts it from that tick's estimate.
  /// The controller calls it when the free behaviour begins (and at reset), so that a new
  /// episode does not start from the wrench the last one ended with.
  void restart() {
    started_ = false;
    wrench_.setZero();
    velocity_.setZero();
  }

 private:
  bool cartesian(const TickContext& context) const;

  double K_y_;
  YieldSettings settings_;
  Eigen::VectorXd offset_;
  Eigen::VectorXd K_qp_, K_qd_;
  // advance(): the filtered wrench, the admittance speed, and J Jᵀ + λ² I factorised (6 × 6, the
  // angular block λ² I when m = 3) for write(). The 6 × 6 matrices are 64-byte aligned: Eigen
  // gives them 32 bytes (288 is not a multiple of 64), and with AVX-512 its factorisation works
  // on blocks whose vectorisation (hence rounding) depends on the address modulo 64, so the same
  // inputs gave results differing in the last bit with where the task was allocated (two soak
  // runs of one seed in one process differed, SoakRunner.SameSeedGivesBitIdenticalRuns).
  Vector6d wrench_ = Vector6d::Zero();
  Vector6d velocity_ = Vector6d::Zero();
  alignas(64) Eigen::Matrix<double, 6, 6> S_ = Eigen::Matrix<double, 6, 6>::Identity();
  alignas(64) Eigen::LLT<Eigen::Matrix<double, 6, 6>> S_factor_;
  bool started_ = false;
};

}  // namespace ahqp::tasks
