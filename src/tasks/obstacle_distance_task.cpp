#include <ahqp/tasks/obstacle_distance_task.hpp>

#include <algorithm>

namespace ahqp::tasks {

ObstacleDistanceTask::ObstacleDistanceTask(std::vector<SphereObstacle> obstacles,
                                           double safe_distance, double active_distance,
                                           double gain, std::string name)
    : Task(std::move(name)),
      obstacles_(std::move(obstacles)),
      safe_distance_(safe_distance),
      active_distance_(active_distance),
      gain_(gain) {}

RowCounts ObstacleDistanceTask::row_counts(const VariableLayout& layout) const {
  return {layout.augmented() ? static_cast<int>(obstacles_.size()) : 0, 0, 0};
}

void ObstacleDistanceTask::set_obstacle(int index, const SphereObstacle& obstacle) {
  obstacles_[static_cast<std::size_t>(index)] = obstacle;
}

void ObstacleDistanceTask::write(const TickContext& context, TaskRows& rows) const {
  const VariableLayout& layout = context.layout;
  if (!layout.augmented()) return;
  rows.A.setZero();
  const Eigen::Vector3d p = context.X_Wd_prev.translation();
  const double span = std::max(active_distance_ - safe_distance_, 1e-9);
  for (std::size_t k = 0; k < obstacles_.size(); ++k) {
    const int r = static_cast<int>(k);
    const Eigen::Vector3d offset = p - obstacles_[k].centre;
    const double norm = offset.norm();
    const double d = norm - obstacles_[k].radius;
    const double alpha = std::clamp((active_distance_ - d) / span, 0.0, 1.0);
    if (alpha == 0.0 || norm < 1e-12) {
      rows.b(r) = 0.0;
      continue;
    }
    rows.A.block(r, layout.xdot_offset(), 1, 3) = alpha * offset.transpose() / norm;
    rows.b(r) = alpha * gain_ * (safe_distance_ - d);
  }
}

}  // namespace ahqp::tasks
