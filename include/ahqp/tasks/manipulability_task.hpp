// Singularity avoidance through the gradient of the manipulability w(q) = √det(J Jᵀ) (IV-C).
#pragma once

#include <ahqp/tasks/task.hpp>

namespace ahqp::tasks {

/// ∂w/∂q (n) from the geometric Jacobian J (6 × n) of a serial chain of revolute joints ordered
/// from the base: the derivative of each column is built from the columns themselves (column i
/// moved by joint j: angular z_j × z_i for j < i, linear z_min(i,j) × v_max(i,j)), and
/// ∂w/∂q_j = w · tr((J Jᵀ)⁻¹ (∂J/∂q_j) Jᵀ). `rows` selects the Cartesian rows (3: linear, 6: all).
/// Returns w. Never allocates. `gradient` has n entries.
double manipulability_gradient(const Eigen::Ref<const Eigen::MatrixXd>& J, int rows,
                               Eigen::Ref<Eigen::VectorXd> gradient);

/// [I 0] χ = k ∇w(q_a): the joints climb the manipulability gradient, n rows.
class ManipulabilityTask final : public Task {
 public:
  explicit ManipulabilityTask(double gain = 1.0, int rows = 6, std::string name = "manipulability")
      : Task(std::move(name)), gain_(gain), rows_(rows) {}

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

 private:
  double gain_;
  int rows_;
};

}  // namespace ahqp::tasks
