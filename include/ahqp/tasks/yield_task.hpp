// The yielding task of the free behaviour: the joint reference follows the measured joints, so the
// joint error accumulated against a steady push, hence the torque the person feels, decays.
#pragma once

#include <ahqp/tasks/task.hpp>

namespace ahqp::tasks {

/// [I Δt  0] χ = K_y Δt (q_a − o − q_d(t−Δt)), n rows: q_d relaxes toward the measured q less the
/// static offset o with time constant 1/K_y. o (default 0) is the part of q − q_d that held an
/// unmodelled load (mass mismatch, friction) at rest before the free behaviour began
/// (ComplianceSupervisor::offset()): keeping it, the joints go on carrying that load, and the
/// person does not hold the model's error. Not in the paper: with the CLIK (10) and the
/// regularisation (11) alone the offset q − q_d built up in the constrained behaviour has no row
/// that reduces it (the CLIK's feedback is on x_a, not on the kinematics of q_d), so the supervisor
/// swaps the target task for this one (docs/controller.md).
class YieldTask final : public Task {
 public:
  using Task::as_yield;  // and its const form
  YieldTask* as_yield() override { return this; }
  explicit YieldTask(double K_y = 5.0, std::string name = "yield")
      : Task(std::move(name)), K_y_(K_y) {}

  RowCounts row_counts(const VariableLayout& layout) const override;
  void write(const TickContext& context, TaskRows& rows) const override;

  double gain() const { return K_y_; }
  void set_gain(double K_y) { K_y_ = K_y; }

  /// Sets o (n entries, or empty for 0). Allocates only when the size changes: size it at setup.
  void set_offset(const Eigen::Ref<const Eigen::VectorXd>& offset) { offset_ = offset; }
  const Eigen::VectorXd& offset() const { return offset_; }

 private:
  double K_y_;
  Eigen::VectorXd offset_;
};

}  // namespace ahqp::tasks
