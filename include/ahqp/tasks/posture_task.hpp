// The postural task (13): the redundancy keeps the joints near a reference configuration.
#pragma once

#include <ahqp/tasks/task.hpp>

namespace ahqp::tasks {

/// [I Δt  0] χ = K Δt (q_ref − q_a), n rows, q_a the measured q. The literal (13) is K = 1/Δt.
class PostureTask final : public Task {
 public:
  using Task::as_posture;  // and its const form
  PostureTask* as_posture() override { return this; }
  PostureTask(const Eigen::VectorXd& q_ref, double gain = 2.0, std::string name = "posture")
      : Task(std::move(name)), q_ref_(q_ref), gain_(gain) {}

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

  /// Same size as at construction (no allocation).
  void set_reference(const Eigen::Ref<const Eigen::VectorXd>& q_ref) { q_ref_ = q_ref; }
  const Eigen::VectorXd& reference() const { return q_ref_; }
  double gain() const { return gain_; }
  void set_gain(double gain) { gain_ = gain; }

 private:
  Eigen::VectorXd q_ref_;
  double gain_;
};

}  // namespace ahqp::tasks
