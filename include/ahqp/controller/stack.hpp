// The stack of tasks: named levels, tasks placed in them, edited while running without allocation,
// with smooth transitions between two placements.
#pragma once

#include <ahqp/solver/hlsp_problem.hpp>
#include <ahqp/tasks/task.hpp>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ahqp::controller {

/// Says that a stack call was misused. Nothing changes when an error is returned.
enum class StackError {
  kNone = 0,
  kUnknownTask,    ///< a task id outside [0, num_tasks())
  kUnknownLevel,   ///< a level index outside [0, num_levels())
  kDuplicateName,  ///< add_level / add_task with a name already used
  kFinalised,      ///< a setup call (add_level, add_task) after the first assembly
  kBadLayout,      ///< the layout is not valid (n ≤ 0 or m not 3 or 6)
};

std::string_view to_string(StackError error);

/// Where a task is: its level (-1: removed from the stack) and whether it is active there.
struct Placement {
  int level = -1;
  bool active = false;
  bool writes() const { return level >= 0 && active; }
  bool operator==(const Placement&) const = default;
};

/// Levels in decreasing priority (index 0 first). Setup (add_level, add_task, capacity) allocates;
/// every edit and every per-tick call afterwards does not.
///
/// Transitions. Edits change the *requested* placement. When the placement in use differs from it,
/// a transition starts: for `fade_time` seconds two problems are assembled, one for the placement
/// in use and one for the requested one, both are solved, and the controller blends the two
/// solutions with weight s(t) = smoothstep(t / fade_time) (blend()). Both solutions satisfy the
/// hard level, so the blend does too when it is feasible (it is a convex set), and the blended q̇_d
/// changes by at most 1.5 Δt / fade_time · |χ_to − χ_from| per tick beyond its own motion. Edits
/// made during a transition are applied when it ends.
class Stack {
 public:
  /// `fade_time` in seconds; 0 switches at once.
  explicit Stack(const tasks::VariableLayout& layout, double fade_time = 0.5);

  const tasks::VariableLayout& layout() const { return layout_; }

  // ---- setup ----
  /// Appends a level below the existing ones; returns its index, or -1 on error (name used,
  /// already finalised).
  int add_level(std::string name);
  /// Registers a task. `level` -1 keeps it out of the stack until insert(). Returns its id or -1.
  int add_task(std::shared_ptr<tasks::Task> task, int level, bool active = true);
  /// The capacity of a problem that can hold any placement: each level can take every task.
  /// Finalises the stack (no more add_level / add_task).
  solver::HlspCapacity capacity();

  // ---- edits (any time; never allocate) ----
  StackError activate(int task);
  StackError deactivate(int task);
  StackError insert(int task, int level);  ///< places a removed task (or moves a placed one)
  StackError remove(int task);
  StackError move(int task, int level);
  /// Deactivates `out` and activates `in` in one transition.
  StackError swap(int out, int in);

  // ---- per tick ----
  /// Calls every task's advance() and steps the transition. Never allocates.
  void advance(const tasks::TickContext& context);
  /// Writes the rows of the placement in use (`requested` false) or of the requested placement
  /// (`requested` true, during a transition) into `problem`, built from capacity(). With
  /// `in_use`, the problem of the placement in use assembled this tick, the requested problem's
  /// levels above first_changed_level() are copied from it instead of written again. Never
  /// allocates.
  solver::HlspError assemble(const tasks::TickContext& context, bool requested,
                             solver::HlspProblem& problem,
                             const solver::HlspProblem* in_use = nullptr) const;
  bool in_transition() const { return in_transition_; }
  /// s ∈ [0, 1]: weight of the requested placement's solution (0 outside a transition).
  double blend() const;
  /// During a transition, the first (highest-priority) level the placement in use and the
  /// requested one write differently: the two problems' levels above it are the same, so the
  /// controller solves them once. num_levels() outside a transition.
  int first_changed_level() const { return in_transition_ ? first_changed_level_ : num_levels(); }
  /// Ends any transition at once (the requested placement is in use from now on).
  void finish_transition();
  /// Number of placement changes that have taken effect (transitions completed or immediate
  /// switches): the controller uses it to know when the requested problem became the one in use.
  long placement_changes() const { return placement_changes_; }

  // ---- queries ----
  int num_levels() const { return static_cast<int>(level_names_.size()); }
  int num_tasks() const { return static_cast<int>(tasks_.size()); }
  int find_level(std::string_view name) const;
  int find_task(std::string_view name) const;
  const std::string& level_name(int level) const { return level_names_[level_index(level)]; }
  tasks::Task& task(int id) { return *tasks_[task_index(id)]; }
  const tasks::Task& task(int id) const { return *tasks_[task_index(id)]; }
  /// A checked task(): nullptr when no task has this id.
  tasks::Task* find(int id) { return valid_task(id) ? tasks_[task_index(id)].get() : nullptr; }
  const tasks::Task* find(int id) const {
    return valid_task(id) ? tasks_[task_index(id)].get() : nullptr;
  }
  /// The task `id` as the kind the controller and scenarios act on (Task::as_target() and the
  /// others). Throws std::invalid_argument naming the id, the task and what it is when `id` names
  /// no task or a task of another kind. Setup: keep the reference, do not look it up per tick.
  tasks::TargetTask& target_task(int id);
  tasks::YieldTask& yield_task(int id);
  tasks::PostureTask& posture_task(int id);
  tasks::CartesianLimitsConstraint& cartesian_limits(int id);
  tasks::CartesianHalfSpaceConstraint& half_spaces(int id);
  /// Ids of every task of one kind, in id order, e.g. ids_of(&tasks::Task::as_target). Setup.
  template <class T>
  std::vector<int> ids_of(T* (tasks::Task::*as)()) const {
    std::vector<int> ids;
    for (std::size_t k = 0; k < tasks_.size(); ++k) {
      if (((*tasks_[k]).*as)() != nullptr) ids.push_back(static_cast<int>(k));
    }
    return ids;
  }
  const Placement& placement(int id) const { return current_[task_index(id)]; }
  const Placement& requested_placement(int id) const { return requested_[task_index(id)]; }
  double fade_time() const { return fade_time_; }
  void set_fade_time(double seconds) { fade_time_ = seconds; }

 private:
  static std::size_t task_index(int id) { return static_cast<std::size_t>(id); }
  static std::size_t level_index(int level) { return static_cast<std::size_t>(level); }
  bool valid_task(int id) const { return id >= 0 && id < num_tasks(); }
  bool valid_level(int level) const { return level >= 0 && level < num_levels(); }

  tasks::VariableLayout layout_;
  double fade_time_;
  bool finalised_ = false;
  std::vector<std::string> level_names_;
  std::vector<std::shared_ptr<tasks::Task>> tasks_;
  std::vector<tasks::RowCounts> row_counts_;
  std::vector<Placement> current_, target_, requested_;
  bool in_transition_ = false;
  double progress_ = 0.0;  // transition progress in [0, 1]
  int first_changed_level_ = 0;
  long placement_changes_ = 0;
};

}  // namespace ahqp::controller
