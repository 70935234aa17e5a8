// The joint impedance law (5) and the output stage that keeps the command within the robot's
// torque and torque-rate limits.
#pragma once

#include <Eigen/Core>

namespace ahqp::controller {

/// τ = K_qd (q̇_d − q̇) + K_qp (q_d − q) + g(q)  (5), diagonal gains (n each). Never allocates.
void joint_impedance(const Eigen::Ref<const Eigen::VectorXd>& K_qp,
                     const Eigen::Ref<const Eigen::VectorXd>& K_qd,
                     const Eigen::Ref<const Eigen::VectorXd>& q_d,
                     const Eigen::Ref<const Eigen::VectorXd>& dq_d,
                     const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& dq,
                     const Eigen::Ref<const Eigen::VectorXd>& g, Eigen::Ref<Eigen::VectorXd> tau);

/// What the output stage had to do this tick.
struct TorqueLimiting {
  bool saturated = false;     ///< some |τ_i| was above τ_max,i
  bool rate_limited = false;  ///< some |τ_i − τ_prev,i| was above τ̇_max,i Δt
};

/// τ_out = clamp(clamp(τ_in, ±τ_max), τ_prev ± τ̇_max Δt). With |τ_prev| ≤ τ_max the result is
/// within both limits. τ_out may alias τ_in. Never allocates.
TorqueLimiting limit_torque(const Eigen::Ref<const Eigen::VectorXd>& tau_in,
                            const Eigen::Ref<const Eigen::VectorXd>& tau_prev,
                            const Eigen::Ref<const Eigen::VectorXd>& tau_max,
                            const Eigen::Ref<const Eigen::VectorXd>& dtau_max, double dt,
                            Eigen::Ref<Eigen::VectorXd> tau_out);

}  // namespace ahqp::controller
