// The closed-loop inverse kinematics task (10), the link between q̇ and ẋ_d.
#pragma once

#include <ahqp/tasks/task.hpp>

namespace ahqp::tasks {

/// Augmented layout (10): [J  −(I + K_p Δt)] χ = K_p (x_d(t−Δt) ⊖ x_a), m rows.
/// Classical layout (6):  J q̇ = ẋ_d(t) + K_p (x_d(t) ⊖ x_a), m rows.
/// J and x_a are taken at the measured q; the orientation error is the rotation vector of
/// R_d R_aᵀ (so3.hpp). m = 3 uses the linear rows only.
class ClikTask final : public Task {
 public:
  /// K_p: diagonal gain (1/s) per Cartesian row (linear x, y, z, angular x, y, z).
  explicit ClikTask(const Vector6d& K_p = Vector6d::Constant(10.0), std::string name = "clik")
      : Task(std::move(name)), K_p_(K_p) {}

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

  const Vector6d& K_p() const { return K_p_; }
  void set_K_p(const Vector6d& K_p) { K_p_ = K_p; }

 private:
  Vector6d K_p_;
};

}  // namespace ahqp::tasks
