// Cartesian velocity or acceleration reduction on the generated reference ẋ_d (Section IV-C).
#pragma once

#include <ahqp/tasks/task.hpp>

namespace ahqp::tasks {

enum class CartesianReduction {
  kVelocity,  ///< w ẋ_d = 0                                  (minimum Cartesian speed)
  kAcceleration,  ///< w (ẋ_d − ẋ_d(t−Δt)) / Δt = 0                (minimum Cartesian acceleration)
};

/// m rows on the ẋ_d part of χ, augmented layout only (0 rows in the classical one).
class CartesianMotionReductionTask final : public Task {
 public:
  explicit CartesianMotionReductionTask(CartesianReduction reduction, double weight = 1.0,
                                        std::string name = "cartesian_reduction")
      : Task(std::move(name)), reduction_(reduction), weight_(weight) {}

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

 private:
  CartesianReduction reduction_;
  double weight_;
};

}  // namespace ahqp::tasks
