#include <ahqp/tasks/regularisation_task.hpp>

namespace ahqp::tasks {
namespace {

// First variable and number of variables of the regularised part.
std::pair<int, int> selected_span(const VariableLayout& layout, RegularisedPart part) {
  switch (part) {
    case RegularisedPart::kJointVelocity:
      return {0, layout.n};
    case RegularisedPart::kCartesianVelocity:
      return {layout.xdot_offset(), layout.xdot_size()};
    case RegularisedPart::kBoth:
      break;
  }
  return {0, layout.num_variables()};
}

}  // namespace

RowCounts RegularisationTask::row_counts(const VariableLayout& layout) const {
  return {selected_span(layout, part_).second, 0, 0};
}

void RegularisationTask::write(const TickContext& context, TaskRows& rows) const {
  const auto [first, count] = selected_span(context.layout, part_);
  rows.A.setZero();
  rows.A.middleCols(first, count).diagonal().setConstant(rho_);
  if (mode_ == RegularisationMode::kChange) {
    rows.b = rho_ * context.chi_prev.segment(first, count);
  } else {
    rows.b.setZero();
  }
}

}  // namespace ahqp::tasks
