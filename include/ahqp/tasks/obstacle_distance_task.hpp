// Keeping the generated tool reference x_d away from spherical obstacles (IV-C), augmented layout.
#pragma once

#include <ahqp/tasks/task.hpp>

#include <vector>

namespace ahqp::tasks {

struct SphereObstacle {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< m, in W
  double radius = 0.0;                               ///< m
};

/// One row per obstacle, on the linear part of ẋ_d:
///   α(d) n̂ᵀ ẋ_d = α(d) K (d_safe − d),   d = ‖p_d − c‖ − r,  n̂ = (p_d − c)/‖p_d − c‖
/// with the activation α(d) = clamp((d_active − d) / (d_active − d_safe), 0, 1): far obstacles
/// give the empty row 0 = 0. p_d is x_d(t−Δt). 0 rows in the classical layout.
class ObstacleDistanceTask final : public Task {
 public:
  ObstacleDistanceTask(std::vector<SphereObstacle> obstacles, double safe_distance = 0.05,
                       double active_distance = 0.15, double gain = 5.0,
                       std::string name = "obstacle_distance");

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

  /// Moves obstacle `index` (no allocation).
  void set_obstacle(int index, const SphereObstacle& obstacle);

 private:
  std::vector<SphereObstacle> obstacles_;
  double safe_distance_, active_distance_, gain_;
};

}  // namespace ahqp::tasks
