// Rotations as rotation vectors: the logarithm and exponential maps of SO(3), and the pose error
// x_d ⊖ x_a used by every Cartesian row (never a difference of Euler angles).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ahqp::tasks {

/// v scaled down so that its norm is at most `cap`, direction kept (an infinite cap leaves it
/// unchanged): the speed and acceleration caps of the Cartesian velocities.
inline Eigen::Vector3d cap_norm(const Eigen::Vector3d& v, double cap) {
  const double norm = v.norm();
  return norm > cap ? Eigen::Vector3d(v * (cap / norm)) : v;
}

/// Rotation vector ω (‖ω‖ ∈ [0, π]) with exp([ω]×) = R. R must be a rotation matrix.
Eigen::Vector3d log_rotation(const Eigen::Matrix3d& R);

/// exp([ω]×) for a rotation vector ω (rad).
Eigen::Matrix3d exp_rotation(const Eigen::Vector3d& omega);

/// Pose error e = x_d ⊖ x_a ∈ R^6 in W: [p_d − p_a; log(R_d R_aᵀ)]. When applied as an angular
/// velocity in W for one second it rotates R_a onto R_d (first-order).
Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& X_Wd,
                                       const Eigen::Isometry3d& X_Wa);

/// x ⊕ v·dt: translation by v_lin·dt, rotation R ← exp([v_ang·dt]×) R (angular velocity in W).
Eigen::Isometry3d integrate_pose(const Eigen::Isometry3d& X_W, const Eigen::Matrix<double, 6, 1>& v,
                                 double dt);

}  // namespace ahqp::tasks
