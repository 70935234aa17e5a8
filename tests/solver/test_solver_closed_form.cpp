// Equality-only hierarchies have a closed form (successive pseudo-inverses, Siciliano & Slotine):
//   x_k = x_{k-1} + (A_k P_{k-1})⁺ (b_k − A_k x_{k-1}),  P_k = P_{k-1} − (A_k P_{k-1})⁺ A_k
//   P_{k-1}.
// It gives the least-norm point of S_{p-1}; with a full-rank last level x is unique.
#include "random_hierarchy.hpp"

#include <ahqp/solver/hlsp_solver.hpp>

#include <gtest/gtest.h>

namespace ahqp::solver {
namespace {

Eigen::MatrixXd pseudo_inverse(const Eigen::MatrixXd& m) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeThinU | Eigen::ComputeThinV);
  Eigen::VectorXd inv = svd.singularValues();
  const double threshold = 1e-10 * std::max(1.0, inv.size() > 0 ? inv(0) : 0.0);
  for (int i = 0; i < inv.size(); ++i) inv(i) = inv(i) > threshold ? 1.0 / inv(i) : 0.0;
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

Eigen::VectorXd successive_pseudo_inverses(const testing::DenseHierarchy& h) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(h.n);
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(h.n, h.n);
  for (const auto& level : h.levels) {
    if (level.A.rows() == 0) continue;
    const Eigen::MatrixXd AP = level.A * P;
    const Eigen::MatrixXd AP_pinv = pseudo_inverse(AP);
    x += AP_pinv * (level.b - level.A * x);
    P -= AP_pinv * AP;
  }
  return x;
}

TEST(HlspSolverClosedForm, EqualityHierarchiesMatchSuccessivePseudoInverses) {
  testing::RandomHierarchy generator(7u);
  for (int trial = 0; trial < 400; ++trial) {
    testing::DenseHierarchy h;
    h.n = generator.uniform_int(1, 9);
    const int num_levels = generator.uniform_int(1, 5);
    for (int k = 0; k < num_levels; ++k) {
      testing::DenseLevel level;
      const int rows = generator.uniform_int(0, h.n);
      level.A = generator.gaussian_matrix(rows, h.n);
      if (rows >= 2 && trial % 3 == 0) level.A.row(rows - 1) = 0.5 * level.A.row(0);  // redundant
      level.b = generator.gaussian_matrix(rows, 1);
      h.levels.push_back(level);
    }
    testing::DenseLevel last;  // full rank: x unique
    last.A = generator.gaussian_matrix(h.n, h.n) + 3.0 * Eigen::MatrixXd::Identity(h.n, h.n);
    last.b = generator.gaussian_matrix(h.n, 1);
    h.levels.push_back(last);

    const Eigen::VectorXd expected = successive_pseudo_inverses(h);
    const HlspProblem problem = testing::make_problem(h);
    HlspSolver solver(problem.capacity());
    const HlspResult& result = solver.solve(problem);
    ASSERT_EQ(result.status, HlspStatus::kOptimal);
    EXPECT_LE((result.x - expected).lpNorm<Eigen::Infinity>(),
              1e-9 * std::max(1.0, expected.lpNorm<Eigen::Infinity>()))
        << "trial " << trial;
    for (std::size_t k = 0; k < h.levels.size(); ++k) {
      EXPECT_NEAR(result.levels[k].violation, testing::dense_violation(h.levels[k], expected),
                  1e-9 * (1.0 + h.levels[k].b.norm()))
          << "trial " << trial << " level " << k;
    }
  }
}

TEST(HlspSolverClosedForm, OverdeterminedLevelIsItsLeastSquaresSolution) {
  // One overdetermined level: the least-squares solution of a full-column-rank system.
  testing::RandomHierarchy generator(11u);
  for (int trial = 0; trial < 100; ++trial) {
    testing::DenseHierarchy h;
    h.n = generator.uniform_int(1, 6);
    testing::DenseLevel level;
    level.A = generator.gaussian_matrix(h.n + 3, h.n);
    level.b = generator.gaussian_matrix(h.n + 3, 1);
    h.levels.push_back(level);
    const Eigen::VectorXd expected = level.A.colPivHouseholderQr().solve(level.b);
    const HlspProblem problem = testing::make_problem(h);
    HlspSolver solver(problem.capacity());
    const HlspResult& result = solver.solve(problem);
    EXPECT_LE((result.x - expected).norm(), 1e-10 * (1.0 + expected.norm()));
  }
}

}  // namespace
}  // namespace ahqp::solver
