// A kinematic loop (20): two frames of the chain held together, (J_1 − J_2) q̇ = 0.
#pragma once

#include <ahqp/tasks/task.hpp>

namespace ahqp::tasks {

/// `rows` = 3 (the frame origins move together) or 6 (also the same angular velocity)
/// equality rows [(J_1 − J_2)  0] χ = 0, Jacobians at the measured q from context.model/data.
class KinematicLoopConstraint final : public Task {
 public:
  /// n joints; frame ids of the robot model. Allocates the Jacobian buffers.
  KinematicLoopConstraint(int n, int frame_1, int frame_2, int rows = 3,
                          std::string name = "kinematic_loop");

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

 private:
  int frame_1_, frame_2_, rows_;
  mutable Eigen::MatrixXd J_1_, J_2_;  // scratch, sized at construction
};

}  // namespace ahqp::tasks
