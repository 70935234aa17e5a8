// Joint torque limits through the inverse dynamics (19), expressed on q̇ through the
// finite-difference acceleration q̈ = (q̇ − q̇(t−Δt)) / Δt.
#pragma once

#include <ahqp/tasks/task.hpp>

namespace ahqp::tasks {

/// n general inequality rows: −τ_max ≤ H (q̇ − q̇_d(t−Δt)) / Δt + m ≤ τ_max, i.e.
///   −s τ_max − m + H q̇_d(t−Δt)/Δt ≤ [H/Δt  0] χ ≤ s τ_max − m + H q̇_d(t−Δt)/Δt
/// with H, m at the measured q (the payload included) and s = `scale`.
class TorqueLimitsConstraint final : public Task {
 public:
  explicit TorqueLimitsConstraint(double scale = 1.0, std::string name = "torque_limits")
      : Task(std::move(name)), scale_(scale) {}

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

 private:
  double scale_;
};

}  // namespace ahqp::tasks
