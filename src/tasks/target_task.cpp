#include <ahqp/tasks/so3.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <algorithm>
#include <cmath>

namespace ahqp::tasks {
TargetTask::TargetTask(const Eigen::Isometry3d& X_Wt, const TargetTaskSettings& settings,
                       std::string name)
    : Task(std::move(name)),
      X_Wt_(X_Wt),
      X_Wt_filtered_(X_Wt),
      X_Wt_stage_(X_Wt),
      settings_(settings) {}

RowCounts TargetTask::row_counts(const VariableLayout& layout) const {
  return {layout.augmented() ? layout.m : 0, 0, 0};
}

void TargetTask::set_target(const Eigen::Isometry3d& X_Wt) {
  X_Wt_ = X_Wt;
}

void TargetTask::reset_target(const Eigen::Isometry3d& X_Wt) {
  X_Wt_ = X_Wt;
  X_Wt_filtered_ = X_Wt;
  X_Wt_stage_ = X_Wt;
}

void TargetTask::advance(const TickContext& context) {
  if (settings_.smoothing_time <= 0.0) {
    X_Wt_filtered_ = X_Wt_stage_ = X_Wt_;
    return;
  }
  if (settings_.smoothing_stages >= 2) {
    // Two first-order stages of half the time constant: critically damped, the output's
    // velocity continuous at a target change.
    const double fraction = std::min(1.0, 2.0 * context.dt / settings_.smoothing_time);
    X_Wt_stage_ = integrate_pose(X_Wt_stage_, pose_error(X_Wt_, X_Wt_stage_), fraction);
    X_Wt_filtered_ =
        integrate_pose(X_Wt_filtered_, pose_error(X_Wt_stage_, X_Wt_filtered_), fraction);
    return;
  }
  // First-order filter on SE(3): move a fraction of the remaining error each tick.
  const double fraction = std::min(1.0, context.dt / settings_.smoothing_time);
  X_Wt_filtered_ = integrate_pose(X_Wt_filtered_, pose_error(X_Wt_, X_Wt_filtered_), fraction);
  X_Wt_stage_ = X_Wt_filtered_;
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
  if (settings_.lead_time <= 0.0) {
    // The on/off bound: beyond max_lead the component along the lead is removed.
    if (distance > settings_.max_lead) {
      const Eigen::Vector3d away = lead / distance;
      const double along = velocity.head<3>().dot(away);
      if (along > 0.0) velocity.head<3>() -= along * away;
    }
  } else if (std::isfinite(settings_.max_lead) && distance > 0.0) {
    // d/dt ½‖lead‖² ≤ (max_lead² − ‖lead‖²) / (2 lead_time): beyond the tool's own speed along
    // it the lead may grow at (max_lead² − d²) / (2 lead_time d), ≈ (max_lead − d) / lead_time
    // near max_lead, unbounded as d → 0 (so the direction's flip at d = 0 changes nothing) and 0
    // beyond max_lead. Continuous in the lead: an on/off removal of the component at max_lead
    // made ẋ_d chatter on the jerk limit while a person held the tool (issue 12.6).
    const Eigen::Vector3d away = lead / distance;
    // The tool's own speed along the lead, J_v q̇ · away (a fixed-size 3-vector: no allocation).
    const double tool_along = context.J.rows() >= 3 && context.J.cols() == context.dq.size()
                                  ? away.dot(context.J.topRows<3>() * context.dq)
                                  : 0.0;
    const double margin = (settings_.max_lead - distance) * (settings_.max_lead + distance);
    const double allowed =
        std::max(0.0, tool_along + margin / (2.0 * settings_.lead_time * distance));
    const double along = velocity.head<3>().dot(away);
    if (along > allowed) velocity.head<3>() -= (along - allowed) * away;
  }
  rows.A.setZero();
  for (int r = 0; r < m; ++r) {
    rows.A(r, layout.xdot_offset() + r) = dt;
    rows.b(r) = dt * velocity(r);
  }
}

}  // namespace ahqp::tasks
