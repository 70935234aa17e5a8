#include <ahqp/tasks/cartesian_motion_reduction_task.hpp>

namespace ahqp::tasks {

RowCounts CartesianMotionReductionTask::row_counts(const VariableLayout& layout) const {
  return {layout.xdot_size(), 0, 0};
}

void CartesianMotionReductionTask::write(const TickContext& context, TaskRows& rows) const {
  const VariableLayout& layout = context.layout;
  const int m = layout.xdot_size();
  if (m == 0) return;
  const double scale = reduction_ == CartesianReduction::kVelocity ? weight_ : weight_ / context.dt;
  rows.A.setZero();
  rows.A.middleCols(layout.xdot_offset(), m).diagonal().setConstant(scale);
  if (reduction_ == CartesianReduction::kVelocity) {
    rows.b.setZero();
  } else {
    rows.b = scale * context.xdot_d_prev.head(m);
  }
}

}  // namespace ahqp::tasks
