#include <ahqp/tasks/joint_displacement_task.hpp>

namespace ahqp::tasks {

RowCounts JointDisplacementTask::row_counts(const VariableLayout& layout) const {
  return {layout.n, 0, 0};
}

void JointDisplacementTask::write(const TickContext& context, TaskRows& rows) const {
  rows.A.setZero();
  rows.A.leftCols(context.layout.n).diagonal() = weights_ * context.dt;
  rows.b.setZero();
}

}  // namespace ahqp::tasks
