// Joint friction model identified for the Franka Panda by Gaz, Cognetti, Oliva, Robuffo Giordano
// and De Luca, "Dynamic Identification of the Franka Emika Panda Robot With Retrieval of Feasible
// Parameters Using Penalty-Based Optimization", IEEE RA-L 2019 (parameters: table 8 of
// shared/reference/panda-parameters.md).
#pragma once

#include <Eigen/Core>

namespace ahqp::sim {

/// τ_f,i(q̇_i) = φ1/(1 + exp(−φ2 (q̇_i + φ3))) − φ1/(1 + exp(−φ2 φ3)): the torque the joint
/// loses to friction (zero at rest, odd-like sigmoid of q̇). The plant applies −τ_f.
struct GazFriction {
  Eigen::Matrix<double, 7, 1> phi1;  ///< N·m
  Eigen::Matrix<double, 7, 1> phi2;  ///< s/rad
  Eigen::Matrix<double, 7, 1> phi3;  ///< rad/s

  /// The Panda's identified values (Gaz et al. 2019).
  static GazFriction panda();

  /// τ_f of joint i (0..6) at joint velocity dq (rad/s), N·m.
  double torque(int i, double dq) const;
};

}  // namespace ahqp::sim
