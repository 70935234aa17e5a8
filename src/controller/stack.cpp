#include <ahqp/controller/stack.hpp>
#include <ahqp/tasks/cartesian_half_space_constraint.hpp>
#include <ahqp/tasks/cartesian_limits_constraint.hpp>
#include <ahqp/tasks/posture_task.hpp>
#include <ahqp/tasks/target_task.hpp>
#include <ahqp/tasks/yield_task.hpp>

#include <algorithm>
#include <stdexcept>

namespace ahqp::controller {

std::string_view to_string(StackError error) {
  switch (error) {
    case StackError::kNone:
      return "none";
    case StackError::kUnknownTask:
      return "unknown task";
    case StackError::kUnknownLevel:
      return "unknown level";
    case StackError::kDuplicateName:
      return "duplicate name";
    case StackError::kFinalised:
      return "stack already finalised";
    case StackError::kBadLayout:
      return "bad variable layout";
  }
  return "unknown";
}

Stack::Stack(const tasks::VariableLayout& layout, double fade_time)
    : layout_(layout), fade_time_(fade_time) {}

int Stack::add_level(std::string name) {
  if (finalised_ || find_level(name) >= 0) return -1;
  level_names_.push_back(std::move(name));
  return num_levels() - 1;
}

int Stack::add_task(std::shared_ptr<tasks::Task> task, int level, bool active) {
  if (finalised_ || !task || find_task(task->name()) >= 0) return -1;
  if (level != -1 && !valid_level(level)) return -1;
  row_counts_.push_back(task->row_counts(layout_));
  tasks_.push_back(std::move(task));
  const Placement placement{level, active};
  current_.push_back(placement);
  target_.push_back(placement);
  requested_.push_back(placement);
  return num_tasks() - 1;
}

solver::HlspCapacity Stack::capacity() {
  finalised_ = true;
  tasks::RowCounts total;
  for (const tasks::RowCounts& counts : row_counts_) total += counts;
  solver::HlspCapacity capacity;
  capacity.num_variables = layout_.num_variables();
  capacity.levels.assign(level_names_.size(), {total.equalities, total.inequalities, total.bounds});
  return capacity;
}

StackError Stack::activate(int task) {
  if (!valid_task(task)) return StackError::kUnknownTask;
  requested_[task_index(task)].active = true;
  return StackError::kNone;
}

StackError Stack::deactivate(int task) {
  if (!valid_task(task)) return StackError::kUnknownTask;
  requested_[task_index(task)].active = false;
  return StackError::kNone;
}

StackError Stack::insert(int task, int level) {
  if (!valid_task(task)) return StackError::kUnknownTask;
  if (!valid_level(level)) return StackError::kUnknownLevel;
  requested_[task_index(task)] = {level, true};
  return StackError::kNone;
}

StackError Stack::remove(int task) {
  if (!valid_task(task)) return StackError::kUnknownTask;
  requested_[task_index(task)].level = -1;
  return StackError::kNone;
}

StackError Stack::move(int task, int level) {
  if (!valid_task(task)) return StackError::kUnknownTask;
  if (!valid_level(level)) return StackError::kUnknownLevel;
  requested_[task_index(task)].level = level;
  return StackError::kNone;
}

StackError Stack::swap(int out, int in) {
  if (!valid_task(out) || !valid_task(in)) return StackError::kUnknownTask;
  requested_[task_index(out)].active = false;
  requested_[task_index(in)].active = true;
  return StackError::kNone;
}

void Stack::advance(const tasks::TickContext& context) {
  for (const auto& task : tasks_) task->advance(context);
  if (in_transition_) {
    progress_ += fade_time_ > 0.0 ? context.dt / fade_time_ : 1.0;
    if (progress_ >= 1.0) finish_transition();
  }
  if (!in_transition_ && !std::equal(current_.begin(), current_.end(), requested_.begin())) {
    std::copy(requested_.begin(), requested_.end(), target_.begin());
    if (fade_time_ > 0.0) {
      in_transition_ = true;
      progress_ = 0.0;
      first_changed_level_ = num_levels();
      for (std::size_t t = 0; t < tasks_.size(); ++t) {
        const Placement& now = current_[t];
        const Placement& next = target_[t];
        if (now.writes() == next.writes() && (!now.writes() || now.level == next.level)) continue;
        if (now.writes()) first_changed_level_ = std::min(first_changed_level_, now.level);
        if (next.writes()) first_changed_level_ = std::min(first_changed_level_, next.level);
      }
    } else {
      std::copy(target_.begin(), target_.end(), current_.begin());
      // An immediate switch keeps the slot: the problem in use is re-assembled in place.
    }
  }
}

void Stack::finish_transition() {
  if (!in_transition_) return;
  std::copy(target_.begin(), target_.end(), current_.begin());
  ++placement_changes_;
  in_transition_ = false;
  progress_ = 0.0;
}

double Stack::blend() const {
  if (!in_transition_) return 0.0;
  const double p = std::clamp(progress_, 0.0, 1.0);
  return p * p * (3.0 - 2.0 * p);
}

int Stack::find_level(std::string_view name) const {
  for (std::size_t k = 0; k < level_names_.size(); ++k) {
    if (level_names_[k] == name) return static_cast<int>(k);
  }
  return -1;
}

namespace {

template <class T>
T& checked(Stack& stack, int id, T* (tasks::Task::*as)(), const char* kind) {
  tasks::Task* task = stack.find(id);
  if (task == nullptr) {
    throw std::invalid_argument("stack: no task with id " + std::to_string(id) + " (expected " +
                                kind + "; the stack has " + std::to_string(stack.num_tasks()) +
                                " tasks)");
  }
  T* typed = (task->*as)();
  if (typed == nullptr) {
    throw std::invalid_argument("stack: task " + std::to_string(id) + " ('" + task->name() +
                                "') is not " + kind);
  }
  return *typed;
}

}  // namespace

tasks::TargetTask& Stack::target_task(int id) {
  return checked(*this, id, &tasks::Task::as_target, "a target task");
}
tasks::YieldTask& Stack::yield_task(int id) {
  return checked(*this, id, &tasks::Task::as_yield, "a yield task");
}
tasks::PostureTask& Stack::posture_task(int id) {
  return checked(*this, id, &tasks::Task::as_posture, "a posture task");
}
tasks::CartesianLimitsConstraint& Stack::cartesian_limits(int id) {
  return checked(*this, id, &tasks::Task::as_cartesian_limits, "a Cartesian limits constraint");
}
tasks::CartesianHalfSpaceConstraint& Stack::half_spaces(int id) {
  return checked(*this, id, &tasks::Task::as_half_spaces, "a Cartesian half-space constraint");
}

int Stack::find_task(std::string_view name) const {
  for (std::size_t k = 0; k < tasks_.size(); ++k) {
    if (tasks_[k]->name() == name) return static_cast<int>(k);
  }
  return -1;
}

solver::HlspError Stack::assemble(const tasks::TickContext& context, bool requested,
                                  solver::HlspProblem& problem,
                                  const solver::HlspProblem* in_use) const {
  const bool requested_rows = requested && in_transition_;
  const std::vector<Placement>& placements = requested_rows ? target_ : current_;
  const solver::HlspError levels_error = problem.set_num_levels(num_levels());
  if (levels_error != solver::HlspError::kNone) return levels_error;
  const int copied = requested_rows && in_use != nullptr && in_use->num_levels() == num_levels()
                         ? first_changed_level_
                         : 0;
  for (int k = 0; k < copied; ++k) {
    const solver::HlspError error = problem.level(k).copy_rows(in_use->level(k));
    if (error != solver::HlspError::kNone) return error;
  }
  for (int k = copied; k < num_levels(); ++k) {
    tasks::RowCounts used;
    for (std::size_t t = 0; t < tasks_.size(); ++t) {
      if (placements[t].writes() && placements[t].level == k) used += row_counts_[t];
    }
    solver::HlspLevel& level = problem.level(k);
    const solver::HlspError error = level.resize(used.equalities, used.inequalities, used.bounds);
    if (error != solver::HlspError::kNone) return error;
    // Each task appends after the rows the tasks before it wrote in this level.
    tasks::RowCounts offset;
    for (std::size_t t = 0; t < tasks_.size(); ++t) {
      if (!placements[t].writes() || placements[t].level != k) continue;
      const tasks::RowCounts& c = row_counts_[t];
      // Non-const Eigen::Ref binds to lvalues only, hence the named blocks.
      auto A = level.A().middleRows(offset.equalities, c.equalities);
      auto b = level.b().segment(offset.equalities, c.equalities);
      auto C = level.C().middleRows(offset.inequalities, c.inequalities);
      auto lower = level.lower().segment(offset.inequalities, c.inequalities);
      auto upper = level.upper().segment(offset.inequalities, c.inequalities);
      auto index = level.bound_index().segment(offset.bounds, c.bounds);
      auto coefficient = level.bound_coefficient().segment(offset.bounds, c.bounds);
      auto bound_lower = level.bound_lower().segment(offset.bounds, c.bounds);
      auto bound_upper = level.bound_upper().segment(offset.bounds, c.bounds);
      tasks::TaskRows rows{A, b, C, lower, upper, index, coefficient, bound_lower, bound_upper};
      tasks_[t]->write(context, rows);
      offset += c;
    }
  }
  return solver::HlspError::kNone;
}

}  // namespace ahqp::controller
