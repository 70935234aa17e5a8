#include <ahqp/tasks/manipulability_task.hpp>

#include <Eigen/Cholesky>

#include <cmath>

namespace ahqp::tasks {

double manipulability_gradient(const Eigen::Ref<const Eigen::MatrixXd>& J, int rows,
                               Eigen::Ref<Eigen::VectorXd> gradient) {
  const int n = static_cast<int>(J.cols());
  // Fixed-size 6 × 6 work so that nothing is allocated for any n.
  alignas(64) Eigen::Matrix<double, 6, 6> JJt = Eigen::Matrix<double, 6, 6>::Identity();
  JJt.topLeftCorner(rows, rows) = J.topRows(rows) * J.topRows(rows).transpose();
  alignas(64) const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(JJt);  // (yield_task.hpp)
  if (llt.info() != Eigen::Success) {
    gradient.setZero();
    return 0.0;
  }
  const Eigen::Matrix<double, 6, 6> JJt_inv = llt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  const double w = std::sqrt(std::max(0.0, JJt.determinant()));
  for (int j = 0; j < n; ++j) {
    // tr((J Jᵀ)⁻¹ ∂J/∂q_j Jᵀ) = Σ_i J_iᵀ (J Jᵀ)⁻¹ ∂J_i/∂q_j, column by column.
    double trace = 0.0;
    const Eigen::Vector3d z_j = J.col(j).tail<3>();
    for (int i = 0; i < n; ++i) {
      Eigen::Matrix<double, 6, 1> dJ_i;
      const int lo = std::min(i, j);
      const int hi = std::max(i, j);
      const Eigen::Vector3d z_lo = J.col(lo).tail<3>();
      dJ_i.head<3>() = z_lo.cross(J.col(hi).head<3>());
      dJ_i.tail<3>() =
          j < i ? Eigen::Vector3d(z_j.cross(J.col(i).tail<3>())) : Eigen::Vector3d::Zero();
      Eigen::Matrix<double, 6, 1> J_i = Eigen::Matrix<double, 6, 1>::Zero();
      Eigen::Matrix<double, 6, 1> dJ_sel = Eigen::Matrix<double, 6, 1>::Zero();
      J_i.head(rows) = J.col(i).head(rows);
      dJ_sel.head(rows) = dJ_i.head(rows);
      trace += J_i.dot(JJt_inv * dJ_sel);
    }
    gradient(j) = w * trace;
  }
  return w;
}

RowCounts ManipulabilityTask::row_counts(const VariableLayout& layout) const {
  return {layout.n, 0, 0};
}

void ManipulabilityTask::write(const TickContext& context, TaskRows& rows) const {
  const int n = context.layout.n;
  rows.A.setZero();
  rows.A.leftCols(n).diagonal().setOnes();
  manipulability_gradient(context.J, rows_, rows.b);
  rows.b *= gain_;
}

}  // namespace ahqp::tasks
