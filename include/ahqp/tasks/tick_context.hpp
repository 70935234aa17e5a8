// The read-only state every task and constraint reads while writing its rows for one tick.
#pragma once

#include <ahqp/robot/joint_limits.hpp>
#include <ahqp/tasks/variable_layout.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ahqp::robot {
class RobotModel;
class RobotData;
}  // namespace ahqp::robot

namespace ahqp::tasks {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Filled by the controller's "update model" stage, sized once by the constructor. Which state
/// each row reads (DESIGN.md): x_a and J come from the measured q; the limits bound the
/// controller's own references q_d(t−Δt), x_d(t−Δt) and the previous solution χ(t−Δt); H and m are
/// evaluated at the measured q.
struct TickContext {
  TickContext() = default;
  /// Sizes every vector and matrix for `layout` (allocates; setup only).
  explicit TickContext(const VariableLayout& layout);

  VariableLayout layout;
  double dt = 1e-3;  ///< control period Δt (s)

  // Measured state and the model evaluated at it.
  Eigen::VectorXd q, dq;                                   ///< measured q, q̇ (n)
  Eigen::Isometry3d X_Wa = Eigen::Isometry3d::Identity();  ///< x_a: controlled frame in W
  Eigen::MatrixXd J;  ///< 6 × n Jacobian of that frame (lin; ang)
  Eigen::MatrixXd H;  ///< n × n inertia H(q)
  Eigen::VectorXd m;  ///< n: Coriolis + centrifugal + gravity
  Eigen::VectorXd g;  ///< n: gravity torque g(q)

  // The controller's own references at t − Δt.
  Eigen::VectorXd q_d_prev;   ///< q_d(t−Δt) (n)
  Eigen::VectorXd dq_d_prev;  ///< q̇ part of χ(t−Δt) (n)
  Eigen::VectorXd ddq_d_prev;  ///< (q̇_d(t−Δt) − q̇_d(t−2Δt)) / Δt (n), for the jerk bounds
  /// Augmented: x_d(t−Δt). Classical: the externally supplied x_d(t) of this tick.
  Eigen::Isometry3d X_Wd_prev = Eigen::Isometry3d::Identity();
  Vector6d xdot_d_prev = Vector6d::Zero();   ///< ẋ_d part of χ(t−Δt) (zero-padded when m = 3)
  Vector6d xddot_d_prev = Vector6d::Zero();  ///< (ẋ_d(t−Δt) − ẋ_d(t−2Δt)) / Δt
  Vector6d xdot_d_ref = Vector6d::Zero();    ///< classical layout: the supplied ẋ_d(t)
  Eigen::VectorXd chi_prev;                  ///< χ(t−Δt) (num_variables)

  const robot::JointLimits* limits = nullptr;  ///< the robot's limits (never null in a tick)
  /// The joint impedance gains K_qp, K_qd of (5) (n each), for rows that bound what the
  /// impedance will make the arm do; null when unknown (tests of single tasks).
  const Eigen::VectorXd* K_qp = nullptr;
  const Eigen::VectorXd* K_qd = nullptr;
  /// For tasks that need other frames (kinematic loop, points along the chain); may be null in
  /// tests of tasks that do not.
  const robot::RobotModel* model = nullptr;
  const robot::RobotData* data = nullptr;
};

}  // namespace ahqp::tasks
