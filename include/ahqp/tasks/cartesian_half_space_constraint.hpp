// Half-space obstacles on the generated tool reference x_d (augmented layout).
#pragma once

#include <ahqp/tasks/task.hpp>

#include <vector>

namespace ahqp::tasks {

/// The allowed side of a plane: normalᵀ p ≤ offset (normal unit, in W; offset in m).
struct HalfSpace {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
};

/// One inequality row per plane on the linear part of ẋ_d, one tick ahead with braking distance:
///   nᵀ ẋ_d ≤ min((h − nᵀ p_d)/Δt, braking(h − nᵀ p_d)),  p_d = x_d(t−Δt),
/// braking() as in velocity_interval.hpp with deceleration `decel`. 0 rows when classical.
/// A reference beyond its plane (h − nᵀ p_d < 0) heads back no faster than it could stop on it,
///   nᵀ ẋ_d ≤ −braking(nᵀ p_d − h),
/// not in one tick: a one-tick return, −d/Δt, is a dead-beat demand that the rate limits of the
/// levels above cannot follow; against two contradictory planes (whose least-violating point is
/// between them) it drove x_d into a limit cycle of ±0.8 m/s (soak, issue 11).
class CartesianHalfSpaceConstraint final : public Task {
 public:
  using Task::as_half_spaces;  // and its const form
  CartesianHalfSpaceConstraint* as_half_spaces() override { return this; }
  explicit CartesianHalfSpaceConstraint(std::vector<HalfSpace> planes, double decel = 6.5,
                                        std::string name = "cartesian_half_spaces");

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

  void set_plane(int index, const HalfSpace& plane);

 private:
  std::vector<HalfSpace> planes_;
  double decel_;
};

}  // namespace ahqp::tasks
