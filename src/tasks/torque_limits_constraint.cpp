#include <ahqp/robot/joint_limits.hpp>
#include <ahqp/tasks/torque_limits_constraint.hpp>

namespace ahqp::tasks {

RowCounts TorqueLimitsConstraint::row_counts(const VariableLayout& layout) const {
  return {0, layout.n, 0};
}

void TorqueLimitsConstraint::write(const TickContext& context, TaskRows& rows) const {
  const int n = context.layout.n;
  const double inv_dt = 1.0 / context.dt;
  rows.C.setZero();
  rows.C.leftCols(n) = context.H * inv_dt;
  // Written in place through `upper` so that no temporary vector is created.
  rows.upper.noalias() = context.H * context.dq_d_prev;
  rows.upper *= inv_dt;
  rows.upper -= context.m;
  rows.lower = rows.upper - scale_ * context.limits->tau_max;
  rows.upper += scale_ * context.limits->tau_max;
}

}  // namespace ahqp::tasks
