// The diagonal joint stiffness that best approximates a desired Cartesian stiffness at a
// configuration (the paper, Section III: a diagonal K_qp cannot realise every Cartesian stiffness).
#pragma once

#include <Eigen/Core>

namespace ahqp::controller {

struct JointStiffnessFit {
  Eigen::VectorXd K_qp;   ///< n, ≥ 0 (N·m/rad); joints that need no compliance get K_max
  double residual = 0.0;  ///< ‖J K_qp⁻¹ Jᵀ − K_x⁻¹‖_F (compliance, m/N and rad/(N·m))
  double relative_residual = 0.0;  ///< residual / ‖K_x⁻¹‖_F
};

/// The fit is linear in the joint compliances c_i = 1/K_qp,i: the Cartesian compliance of a
/// diagonal joint stiffness is J diag(c) Jᵀ = Σ c_i J_i J_iᵀ. So it solves, with the project's
/// hierarchical solver, level 0: c ≥ 0; level 1: Σ c_i J_i J_iᵀ ≈ K_x⁻¹ in the Frobenius norm
/// (the r(r+1)/2 entries of the upper triangle, off-diagonals weighted √2); level 2: ‖c‖ minimal
/// (makes c unique when r(r+1)/2 < n). J is r × n (r = 3: position, 6: pose) at the configuration;
/// K_x is r × r symmetric positive definite. A residual of 0 means K_x is realised exactly.
/// Allocates: for setup and configuration, not for the tick.
JointStiffnessFit fit_joint_stiffness(const Eigen::MatrixXd& J, const Eigen::MatrixXd& K_x,
                                      double K_max = 1e5);

}  // namespace ahqp::controller
