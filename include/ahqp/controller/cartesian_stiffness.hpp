// The diagonal joint stiffness that best approximates a desired Cartesian stiffness, at one
// configuration or along a motion (a set of configurations), inside the robot's gain bounds, and
// the joint damping of a damping ratio (the paper, Section III: a diagonal K_qp cannot realise
// every Cartesian stiffness). docs/controller.md, "Cartesian stiffness → joint gains".
#pragma once

#include <ahqp/robot/robot_model.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace ahqp::controller {

/// The bounds the configuration allows (io::bounds, docs/configuration.md): K_qp ≤ 3000 N·m/rad,
/// K_qd ≤ 100 N·m·s/rad, inside libfranka's joint impedance range.
inline constexpr double kFitJointStiffnessMax = 3000.0;
inline constexpr double kFitJointDampingMax = 100.0;

struct JointStiffnessFitSettings {
  /// Per joint (n each; empty: 0 and kFitJointStiffnessMax for every joint), N·m/rad. The fit
  /// keeps K_min ≤ K_qp ≤ K_max; K_min may be 0 (that joint may be made free).
  Eigen::VectorXd K_min, K_max;
  /// The stiffness of the joints K_x does not determine (n; e.g. the robot folder's default);
  /// empty: the smallest compliance (K_max) for them.
  Eigen::VectorXd K_default;
  /// Above this worst relative residual over the poses the fit is refused (`ok` false).
  double max_relative_residual = 0.1;
  /// K_qd,i = 2 ζ √(K_qp,i H_ii), H_ii the joint-space inertia's diagonal averaged over the poses;
  /// clamped to [0, D_max] (D_max: n, empty: kFitJointDampingMax). ζ ≤ 0: K_qd not derived.
  double damping_ratio = 1.0;
  Eigen::VectorXd D_max;
};

struct JointStiffnessFit {
  Eigen::VectorXd K_qp;  ///< n (N·m/rad), inside the bounds
  Eigen::VectorXd K_qd;  ///< n (N·m·s/rad) from the damping ratio; empty when not derived
  /// Per pose: ‖K_x^½ J K_qp⁻¹ Jᵀ K_x^½ − I‖_F / √r, the unit-free mismatch between the realised
  /// Cartesian compliance and K_x⁻¹ (0: K_x realised exactly; 0.1: about 10 % per direction).
  std::vector<double> pose_relative_residual;
  double relative_residual = 0.0;  ///< the worst of pose_relative_residual
  int worst_pose = 0;
  /// ‖J K_qp⁻¹ Jᵀ − K_x⁻¹‖_F at the worst pose (m/N and rad/(N·m)).
  double residual = 0.0;
  std::vector<int> at_upper_bound, at_lower_bound;  ///< joints (0-based) on a bound
  std::vector<int> damping_clamped;                 ///< joints whose K_qd was cut to D_max
  bool ok = true;                                   ///< relative_residual ≤ max_relative_residual
  std::string message;  ///< why not ok (the residual, the pose, the joints on a bound)
};

/// The fit is linear in the joint compliances c_i = 1/K_qp,i: the Cartesian compliance of a
/// diagonal joint stiffness is J diag(c) Jᵀ = Σ c_i J_i J_iᵀ. With W = K_x^½ it solves, with the
/// project's hierarchical solver, level 0: 1/K_max ≤ c ≤ 1/K_min; level 1: W J_p diag(c) J_pᵀ W ≈ I
/// for every pose p together, in the Frobenius norm (the upper triangles, off-diagonals weighted
/// √2); level 2: c ≈ 1/K_default relatively (else ‖c‖ minimal), which fixes the joints level 1
/// leaves free. Each J_p is r × n (r = 3: position, 6: pose), K_x is r × r symmetric positive
/// definite. The realised Cartesian stiffness at a pose is (J K_qp⁻¹ Jᵀ)⁻¹ = J⁺ᵀ K_qp J⁺ with the
/// stiffness-weighted pseudo-inverse J⁺ = K_qp⁻¹ Jᵀ (J K_qp⁻¹ Jᵀ)⁻¹. K_qd is not derived here (no
/// inertia). Allocates: for setup and configuration, not for the tick.
JointStiffnessFit fit_joint_stiffness(const std::vector<Eigen::MatrixXd>& J,
                                      const Eigen::MatrixXd& K_x,
                                      const JointStiffnessFitSettings& settings = {});
/// One pose.
JointStiffnessFit fit_joint_stiffness(const Eigen::MatrixXd& J, const Eigen::MatrixXd& K_x,
                                      const JointStiffnessFitSettings& settings = {});

/// Along a motion: J of the model's tool frame (its first r rows: r = K_x's size, 3 or 6) and
/// the joint-space inertia H at each configuration of `poses` (n each, at least one), then the
/// fit above and K_qd from settings.damping_ratio. Throws std::invalid_argument for a pose of the
/// wrong size or a K_x that is not 3 × 3 or 6 × 6.
JointStiffnessFit fit_joint_gains(const robot::RobotModel& model,
                                  const std::vector<Eigen::VectorXd>& poses,
                                  const Eigen::MatrixXd& K_x,
                                  const JointStiffnessFitSettings& settings = {});

}  // namespace ahqp::controller
