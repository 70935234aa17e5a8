// Half-space obstacles for chosen points along the kinematic chain (linearised distance).
#pragma once

#include <ahqp/tasks/cartesian_half_space_constraint.hpp>
#include <ahqp/tasks/task.hpp>

#include <vector>

namespace ahqp::tasks {

/// A point fixed on the body of a frame: p_W = X_WF · offset_F.
struct ChainPoint {
  int frame = -1;
  Eigen::Vector3d offset_F = Eigen::Vector3d::Zero();
};

/// One inequality row per (point, plane) pair, at the measured q (the only configuration the
/// model is evaluated at each tick):  nᵀ J_p q̇ ≤ γ (h − nᵀ p) / Δt,  J_p the point's 3 × n
/// Jacobian. γ ∈ (0, 1] is the velocity-damper gain of the linearised distance (the point may
/// close a fraction γ of its distance per tick).
class ChainHalfSpaceConstraint final : public Task {
 public:
  ChainHalfSpaceConstraint(int n, std::vector<ChainPoint> points, std::vector<HalfSpace> planes,
                           double gamma = 0.01, std::string name = "chain_half_spaces");

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

 private:
  std::vector<ChainPoint> points_;
  std::vector<HalfSpace> planes_;
  double gamma_;
  mutable Eigen::MatrixXd J_frame_;  // 6 × n scratch, sized at construction
};

}  // namespace ahqp::tasks
