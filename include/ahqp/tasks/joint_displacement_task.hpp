// Minimum (weighted) joint displacement per tick, one of the classical behaviours of IV-C.
#pragma once

#include <ahqp/tasks/task.hpp>

namespace ahqp::tasks {

/// min Σ w_i² (q_d,i(t) − q_d,i(t−Δt))²:  diag(w) Δt q̇ = 0, n rows. Heavier weights make a joint
/// move less than the others (e.g. the base joints of a heavy arm).
class JointDisplacementTask final : public Task {
 public:
  explicit JointDisplacementTask(const Eigen::VectorXd& weights,
                                 std::string name = "joint_displacement")
      : Task(std::move(name)), weights_(weights) {}

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

 private:
  Eigen::VectorXd weights_;
};

}  // namespace ahqp::tasks
