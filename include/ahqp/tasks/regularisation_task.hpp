// The regularisation task of Section IV-B (11) as its own level: numerical stability and smooth
// transitions.
#pragma once

#include <ahqp/tasks/task.hpp>

namespace ahqp::tasks {

enum class RegularisedPart { kJointVelocity, kCartesianVelocity, kBoth };
enum class RegularisationMode {
  kMagnitude,  ///< ρ χ_s = 0
  kChange,     ///< ρ (χ_s − χ_s(t−Δt)) = 0
};

/// ρ S χ = 0 or ρ S (χ − χ(t−Δt)) = 0, S selecting q̇ (n rows), ẋ_d (m rows) or both.
/// The Cartesian part has no rows in the classical layout.
class RegularisationTask final : public Task {
 public:
  explicit RegularisationTask(double rho = 1.0, RegularisedPart part = RegularisedPart::kBoth,
                              RegularisationMode mode = RegularisationMode::kMagnitude,
                              std::string name = "regularisation")
      : Task(std::move(name)), rho_(rho), part_(part), mode_(mode) {}

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

  double rho() const { return rho_; }
  void set_rho(double rho) { rho_ = rho; }

 private:
  double rho_;
  RegularisedPart part_;
  RegularisationMode mode_;
};

}  // namespace ahqp::tasks
