#include <ahqp/tasks/posture_task.hpp>

namespace ahqp::tasks {

RowCounts PostureTask::row_counts(const VariableLayout& layout) const {
  return {layout.n, 0, 0};
}

void PostureTask::write(const TickContext& context, TaskRows& rows) const {
  const int n = context.layout.n;
  const double dt = context.dt;
  rows.A.setZero();
  rows.A.leftCols(n).diagonal().setConstant(dt);
  rows.b = gain_ * dt * (q_ref_ - context.q);
}

}  // namespace ahqp::tasks
