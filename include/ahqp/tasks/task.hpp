// The interface every task and constraint implements: it knows its row counts at setup and writes
// its rows for one tick into blocks of a solver level that it is handed.
#pragma once

#include <ahqp/tasks/tick_context.hpp>
#include <ahqp/tasks/variable_layout.hpp>

#include <Eigen/Core>

#include <string>

namespace ahqp::tasks {

class TargetTask;
class YieldTask;
class PostureTask;
class CartesianLimitsConstraint;
class CartesianHalfSpaceConstraint;

/// How many rows of each kind a task writes. Fixed once the layout is known.
struct RowCounts {
  int equalities = 0;    ///< rows of A χ = b
  int inequalities = 0;  ///< rows of lower ≤ C χ ≤ upper
  int bounds = 0;        ///< rows lower ≤ coefficient · χ[index] ≤ upper

  RowCounts& operator+=(const RowCounts& other) {
    equalities += other.equalities;
    inequalities += other.inequalities;
    bounds += other.bounds;
    return *this;
  }
};

/// The blocks a task writes, each with exactly the task's row counts and num_variables columns.
/// The task overwrites every entry of every block (callers do not zero them first).
struct TaskRows {
  Eigen::Ref<Eigen::MatrixXd> A;
  Eigen::Ref<Eigen::VectorXd> b;
  Eigen::Ref<Eigen::MatrixXd> C;
  Eigen::Ref<Eigen::VectorXd> lower;
  Eigen::Ref<Eigen::VectorXd> upper;
  Eigen::Ref<Eigen::VectorXi> bound_index;
  Eigen::Ref<Eigen::VectorXd> bound_coefficient;
  Eigen::Ref<Eigen::VectorXd> bound_lower;
  Eigen::Ref<Eigen::VectorXd> bound_upper;
};

/// A task (an objective, placed at a soft level) or a constraint (inequalities and bounds, placed
/// at the hard level 0): the controller's stack decides the level. Users extend this class.
class Task {
 public:
  explicit Task(std::string name) : name_(std::move(name)) {}
  virtual ~Task() = default;
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;

  const std::string& name() const { return name_; }

  /// Rows written for `layout`. Called at setup; must not change afterwards.
  virtual RowCounts row_counts(const VariableLayout& layout) const = 0;

  /// Called once per tick before any write: tasks with internal state (filtered references)
  /// advance it here. Never allocates, throws or prints.
  virtual void advance(const TickContext& /*context*/) {}

  /// Writes this tick's rows. A pure function of the context and the parameters (it may be called
  /// twice per tick during a transition). Never allocates, throws or prints.
  virtual void write(const TickContext& context, TaskRows& rows) const = 0;

  // ---- capabilities: the tasks the controller, the supervisor and scenarios act on ----
  /// This task as the kind the controller acts on, or nullptr when it is another kind. Each is
  /// overridden by its own class only (TargetTask::as_target() returns itself), so that finding
  /// "the target task" of a stack is a checked query, not a cast on an id
  /// (controller::Stack::target_task() and the others throw for a wrong id).
  virtual TargetTask* as_target() { return nullptr; }
  virtual YieldTask* as_yield() { return nullptr; }
  virtual PostureTask* as_posture() { return nullptr; }
  virtual CartesianLimitsConstraint* as_cartesian_limits() { return nullptr; }
  virtual CartesianHalfSpaceConstraint* as_half_spaces() { return nullptr; }
  const TargetTask* as_target() const { return const_cast<Task*>(this)->as_target(); }
  const YieldTask* as_yield() const { return const_cast<Task*>(this)->as_yield(); }
  const PostureTask* as_posture() const { return const_cast<Task*>(this)->as_posture(); }
  const CartesianLimitsConstraint* as_cartesian_limits() const {
    return const_cast<Task*>(this)->as_cartesian_limits();
  }
  const CartesianHalfSpaceConstraint* as_half_spaces() const {
    return const_cast<Task*>(this)->as_half_spaces();
  }

 private:
  std::string name_;
};

}  // namespace ahqp::tasks
