#include <ahqp/tasks/so3.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <algorithm>

namespace ahqp::tasks {
TargetTask::TargetTask(const Eigen::Isometry3d& X_Wt, const TargetTaskSettings& settings,
                       std::string name)
    : Task(std::move(name)), X_Wt_(X_Wt), X_Wt_filtered_(X_Wt), settings_(settings) {}

RowCounts TargetTask::row_counts(const VariableLayout& layout) const {
  return {layout.augmented() ? layout.m : 0, 0, 0};
}

void TargetTask::set_target(const Eigen::Isometry3d& X_Wt) {
  X_Wt_ = X_Wt;
}

void TargetTask::reset_target(const Eigen::Isometry3d& X_Wt) {
  X_Wt_ = X_Wt;
  X_Wt_filtered_ = X_Wt;
}

void TargetTask::advance(const TickContext& context) {
  if (settings_.smoothing_time <= 0.0) {
    X_Wt_filtered_ = X_Wt_;
    return;
  }
  // First-order filter on SE(3): move a fraction of the remaining error each tick.
  const double fraction = std::min(1.0, context.dt / settings_.smoothing_time);
  X_Wt_filtered_ = integrate_pose(X_Wt_filtered_, pose_error(X_Wt_, X_Wt_filtered_), fraction);
}

void TargetTask::write(const TickContext& context, TaskRows& rows) const {
  const VariableLayout& layout = context.layout;
  if (!layout.augmented()) return;
  const int m = layout.m;
  const double dt = context.dt;
  const Vector6d e = pose_error(X_Wt_filtered_, context.X_Wd_prev);
  Vector6d velocity;
  velocity.head<3>() = cap_norm(settings_.K_t * e.head<3>(), settings_.max_linear_speed);
  velocity.tail<3>() = cap_norm(settings_.K_t * e.tail<3>(), settings_.max_angular_speed);
  const Eigen::Vector3d lead = context.X_Wd_prev.translation() - context.X_Wa.translation();
  const double distance = lead.norm();
  if (distance > settings_.max_lead) {
    const Eigen::Vector3d away = lead / distance;
    const double along = velocity.head<3>().dot(away);
    if (along > 0.0) velocity.head<3>() -= along * away;
  }
  rows.A.setZero();
  for (int r = 0; r < m; ++r) {
    rows.A(r, layout.xdot_offset() + r) = dt;
    rows.b(r) = dt * velocity(r);
  }
}

}  // namespace ahqp::tasks
