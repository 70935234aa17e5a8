// Limits on the generated Cartesian reference (15)-(16): a position box on x_d with braking
// distance, velocity and acceleration on ẋ_d, as bound rows (augmented layout only).
#pragma once

#include <ahqp/tasks/task.hpp>

namespace ahqp::tasks {

struct CartesianLimits {
  Eigen::Vector3d p_min = Eigen::Vector3d::Constant(-1e300);  ///< m, box on x_d's position in W
  Eigen::Vector3d p_max = Eigen::Vector3d::Constant(1e300);
  /// |ẋ_d| per component (linear m/s, angular rad/s); default 1.7 m/s and 2.5 rad/s. The rows
  /// also bound each component by the robot's tool speed limit (JointLimits::tool_*_max, a bound
  /// on the norm of the linear and of the angular part) divided by √3, so that the norm of every
  /// ẋ_d the rows allow stays within it (‖v‖₂ ≤ √3 ‖v‖∞).
  Vector6d xdot_max = (Vector6d() << 1.7, 1.7, 1.7, 2.5, 2.5, 2.5).finished();
  /// |ẍ_d| per component (m/s², rad/s²); default 13 m/s² and 25 rad/s². The default stack takes
  /// the robot folder's (robot.yaml `workspace.xddot_max`, controller::default_cartesian_limits).
  Vector6d xddot_max = (Vector6d() << 13.0, 13.0, 13.0, 25.0, 25.0, 25.0).finished();
  bool position = true;
  bool velocity = true;
  bool acceleration = true;
  /// Fraction of the acceleration limit the braking bound of the box assumes.
  double braking_fraction = 0.5;
};

/// m bound rows on ẋ_d, built per component like JointLimitsConstraint: box+braking (x_d(t−Δt)),
/// velocity (xdot_max and the tool's norm limit / √3), acceleration (ẋ_d(t−Δt)) in that priority. 0
/// rows in the classical layout.
class CartesianLimitsConstraint final : public Task {
 public:
  using Task::as_cartesian_limits;  // and its const form
  CartesianLimitsConstraint* as_cartesian_limits() override { return this; }
  explicit CartesianLimitsConstraint(const CartesianLimits& limits = {},
                                     std::string name = "cartesian_limits")
      : Task(std::move(name)), limits_(limits) {}

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

  CartesianLimits& limits() { return limits_; }
  const CartesianLimits& limits() const { return limits_; }

 private:
  CartesianLimits limits_;
};

}  // namespace ahqp::tasks
