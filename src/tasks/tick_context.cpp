#include <ahqp/tasks/tick_context.hpp>

namespace ahqp::tasks {

std::string_view to_string(Layout layout) {
  switch (layout) {
    case Layout::kAugmented:
      return "augmented";
    case Layout::kClassical:
      return "classical";
  }
  return "unknown";
}

TickContext::TickContext(const VariableLayout& layout_in) : layout(layout_in) {
  const int n = layout.n;
  q = Eigen::VectorXd::Zero(n);
  dq = Eigen::VectorXd::Zero(n);
  J = Eigen::MatrixXd::Zero(6, n);
  H = Eigen::MatrixXd::Identity(n, n);
  m = Eigen::VectorXd::Zero(n);
  g = Eigen::VectorXd::Zero(n);
  q_d_prev = Eigen::VectorXd::Zero(n);
  dq_d_prev = Eigen::VectorXd::Zero(n);
  ddq_d_prev = Eigen::VectorXd::Zero(n);
  chi_prev = Eigen::VectorXd::Zero(layout.num_variables());
}

}  // namespace ahqp::tasks
