#include <ahqp/tasks/yield_task.hpp>

namespace ahqp::tasks {

RowCounts YieldTask::row_counts(const VariableLayout& layout) const {
  return {layout.n, 0, 0};
}

void YieldTask::write(const TickContext& context, TaskRows& rows) const {
  const double dt = context.dt;
  rows.A.setZero();
  rows.A.leftCols(context.layout.n).diagonal().setConstant(dt);
  rows.b = K_y_ * dt * (context.q - context.q_d_prev);
  if (offset_.size() == rows.b.size()) rows.b -= K_y_ * dt * offset_;
}

}  // namespace ahqp::tasks
