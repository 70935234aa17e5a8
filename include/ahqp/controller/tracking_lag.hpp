// The tracking error the joint impedance law (5) is expected to show with nobody touching the arm:
// a per-joint model of how far the measured q lags the moving reference q_d, so the compliance
// supervisor judges only the part of q − q_d that the reference motion does not explain.
#pragma once

#include <Eigen/Core>

namespace ahqp::controller {

/// Per joint i, the error e = q_d − q of the unloaded arm under τ = K_d(q̇_d − q̇) + K_p(q_d − q) + g
/// obeys, with the plant  H q̈ + C(q, q̇) q̇ + g + D q̇ = τ  and the coupling through H kept only on
/// the input side,
///
///     H_ii ë + (K_d,i + D_i) ė + K_p,i e = (H q̈_d)_i + (C q̇)_i + D_i q̇_d,i,
///
/// integrated with implicit Euler (stable for every Δt) for the lag l = q − q_d = −e. D is the
/// joint's viscous damping (the model file's; zero when it has none); C(q, q̇) q̇ = m − g.
class TrackingLag {
 public:
  explicit TrackingLag(int num_joints = 0);

  /// Zero error and rate (the arm at rest on its reference). Never allocates.
  void reset();

  /// One tick. H: n × n inertia; bias, gravity: m(q, q̇) and g(q) (n); ddq_d, dq_d: the
  /// reference's acceleration and velocity; K_p, K_d, D: n each. Never allocates.
  void step(double dt, const Eigen::Ref<const Eigen::MatrixXd>& H,
            const Eigen::Ref<const Eigen::VectorXd>& bias,
            const Eigen::Ref<const Eigen::VectorXd>& gravity,
            const Eigen::Ref<const Eigen::VectorXd>& ddq_d,
            const Eigen::Ref<const Eigen::VectorXd>& dq_d,
            const Eigen::Ref<const Eigen::VectorXd>& K_p,
            const Eigen::Ref<const Eigen::VectorXd>& K_d,
            const Eigen::Ref<const Eigen::VectorXd>& D);

  /// The predicted q − q_d (n).
  const Eigen::VectorXd& expected() const { return lag_; }

 private:
  Eigen::VectorXd lag_;   // l = q − q_d
  Eigen::VectorXd rate_;  // dl/dt
};

}  // namespace ahqp::controller
