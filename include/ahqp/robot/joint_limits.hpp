// Joint limits of a robot: positions from the model file, the rest from its limits file.
#pragma once

#include <Eigen/Core>

namespace ahqp::robot {

/// Symmetric limits except positions. Units: rad, rad/s, rad/s², rad/s³, N·m, N·m/s.
struct JointLimits {
  Eigen::VectorXd q_min, q_max;      ///< position range (from the model's joint ranges)
  Eigen::VectorXd dq_max;            ///< |q̇| limit
  Eigen::VectorXd ddq_max;           ///< |q̈| limit
  Eigen::VectorXd dddq_max;          ///< |q⃛| (jerk) limit
  Eigen::VectorXd tau_max;           ///< |τ| limit
  Eigen::VectorXd dtau_max;          ///< |τ̇| limit
  double tool_linear_velocity_max = 0.0;   ///< m/s, 0 when not given
  double tool_angular_velocity_max = 0.0;  ///< rad/s, 0 when not given
};

}  // namespace ahqp::robot
