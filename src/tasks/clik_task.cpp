#include <ahqp/tasks/clik_task.hpp>
#include <ahqp/tasks/so3.hpp>

namespace ahqp::tasks {

RowCounts ClikTask::row_counts(const VariableLayout& layout) const {
  return {layout.m, 0, 0};
}

void ClikTask::write(const TickContext& context, TaskRows& rows) const {
  const VariableLayout& layout = context.layout;
  const int m = layout.m;
  const Vector6d e = pose_error(context.X_Wd_prev, context.X_Wa);
  rows.A.setZero();
  rows.A.leftCols(layout.n) = context.J.topRows(m);
  if (layout.augmented()) {
    for (int r = 0; r < m; ++r) {
      rows.A(r, layout.xdot_offset() + r) = -(1.0 + K_p_(r) * context.dt);
      rows.b(r) = K_p_(r) * e(r);
    }
  } else {
    for (int r = 0; r < m; ++r) rows.b(r) = context.xdot_d_ref(r) + K_p_(r) * e(r);
  }
}

}  // namespace ahqp::tasks
