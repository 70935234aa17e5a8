#include <ahqp/controller/cartesian_stiffness.hpp>
#include <ahqp/solver/hlsp_solver.hpp>

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>

namespace ahqp::controller {

JointStiffnessFit fit_joint_stiffness(const Eigen::MatrixXd& J, const Eigen::MatrixXd& K_x,
                                      double K_max) {
  const int r = static_cast<int>(J.rows());
  const int n = static_cast<int>(J.cols());
  const int entries = r * (r + 1) / 2;
  const Eigen::MatrixXd C_x = K_x.llt().solve(Eigen::MatrixXd::Identity(r, r));

  solver::HlspCapacity capacity;
  capacity.num_variables = n;
  capacity.levels = {{0, 0, n}, {entries, 0, 0}, {n, 0, 0}};
  solver::HlspProblem problem(capacity);
  solver::HlspLevel& positive = problem.level(0);
  positive.resize(0, 0, n);
  for (int i = 0; i < n; ++i) {
    positive.bound_index()(i) = i;
    positive.bound_coefficient()(i) = 1.0;
    positive.bound_lower()(i) = 0.0;
    positive.bound_upper()(i) = std::numeric_limits<double>::infinity();
  }
  solver::HlspLevel& fit = problem.level(1);
  fit.resize(entries, 0, 0);
  int row = 0;
  for (int a = 0; a < r; ++a) {
    for (int b = a; b < r; ++b, ++row) {
      const double weight = a == b ? 1.0 : std::sqrt(2.0);
      for (int i = 0; i < n; ++i) fit.A()(row, i) = weight * J(a, i) * J(b, i);
      fit.b()(row) = weight * C_x(a, b);
    }
  }
  // The compliances are ~1e-3; scale the tie-breaking level well below the fit.
  solver::HlspLevel& smallest = problem.level(2);
  smallest.resize(n, 0, 0);
  smallest.A().setIdentity();
  smallest.b().setZero();

  solver::HlspSolver solver(capacity);
  const solver::HlspResult& result = solver.solve(problem);
  JointStiffnessFit out;
  out.K_qp.resize(n);
  Eigen::MatrixXd C_fit = Eigen::MatrixXd::Zero(r, r);
  for (int i = 0; i < n; ++i) {
    const double c = std::max(result.x(i), 0.0);
    out.K_qp(i) = c > 1.0 / K_max ? 1.0 / c : K_max;
    C_fit += (1.0 / out.K_qp(i)) * J.col(i) * J.col(i).transpose();
  }
  out.residual = (C_fit - C_x).norm();
  out.relative_residual = out.residual / C_x.norm();
  return out;
}

}  // namespace ahqp::controller
