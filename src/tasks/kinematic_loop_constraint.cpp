#include <ahqp/robot/robot_model.hpp>
#include <ahqp/tasks/kinematic_loop_constraint.hpp>

namespace ahqp::tasks {

KinematicLoopConstraint::KinematicLoopConstraint(int n, int frame_1, int frame_2, int rows,
                                                 std::string name)
    : Task(std::move(name)),
      frame_1_(frame_1),
      frame_2_(frame_2),
      rows_(rows),
      J_1_(Eigen::MatrixXd::Zero(6, n)),
      J_2_(Eigen::MatrixXd::Zero(6, n)) {}

RowCounts KinematicLoopConstraint::row_counts(const VariableLayout& /*layout*/) const {
  return {rows_, 0, 0};
}

void KinematicLoopConstraint::write(const TickContext& context, TaskRows& rows) const {
  robot::frame_jacobian(*context.model, *context.data, frame_1_, J_1_);
  robot::frame_jacobian(*context.model, *context.data, frame_2_, J_2_);
  rows.A.setZero();
  rows.A.leftCols(context.layout.n) = J_1_.topRows(rows_) - J_2_.topRows(rows_);
  rows.b.setZero();
}

}  // namespace ahqp::tasks
