// A certificate of lexicographic optimality computed from the returned x alone: for every level
// k, x minimises level k's objective over the set the higher levels leave (their equality and
// violated rows at their values at x, their satisfied rows inside their intervals). The test
// finds multipliers μ (free) for the fixed rows and λ ≥ 0 for the higher rows at a bound with
// non-negative least squares, and checks that they cancel the gradient of level k. By induction
// over the levels, this proves x ∈ S_{p-1} of FORMAT.md.
#include "nnls.hpp"
#include "random_hierarchy.hpp"

#include <ahqp/io/hlsp_json.hpp>
#include <ahqp/solver/hlsp_solver.hpp>

#include <gtest/gtest.h>

#include <filesystem>

namespace ahqp::solver {
namespace {

using testing::DenseHierarchy;
using testing::DenseRow;

double row_tolerance(const DenseRow& row, double x_scale) {
  double bound = 0.0;
  if (std::isfinite(row.lower)) bound = std::abs(row.lower);
  if (std::isfinite(row.upper)) bound = std::max(bound, std::abs(row.upper));
  return 1e-9 * (row.c.norm() * x_scale + bound);
}

/// The stationarity defect of level k at x, relative to the level's gradient scale (a value
/// near 0 certifies optimality of the level; order 1 means a descent direction exists).
double kkt_defect(const DenseHierarchy& h, int k, const Eigen::VectorXd& x) {
  const int n = h.n;
  const double xs = std::max(1.0, x.lpNorm<Eigen::Infinity>());
  std::vector<Eigen::RowVectorXd> fixed;
  std::vector<Eigen::RowVectorXd> at_bound;  // signed so that λ ≥ 0 holds the row inside
  for (int j = 0; j < k; ++j) {
    const auto& level = h.levels[static_cast<std::size_t>(j)];
    for (int i = 0; i < level.A.rows(); ++i) fixed.push_back(level.A.row(i));
    for (const DenseRow& row : level.rows) {
      const double v = row.c.dot(x);
      const double tol = row_tolerance(row, xs);
      if (v < row.lower - tol || v > row.upper + tol || row.lower == row.upper) {
        fixed.push_back(row.c);
      } else {
        if (v >= row.upper - tol) at_bound.push_back(row.c);
        if (v <= row.lower + tol) at_bound.push_back(-row.c);
      }
    }
  }
  const auto& level = h.levels[static_cast<std::size_t>(k)];
  Eigen::VectorXd g = level.A.transpose() * (level.A * x - level.b);
  double data_scale = 0.0;
  double force_scale = 0.0;
  for (int i = 0; i < level.A.rows(); ++i) {
    const double norm = level.A.row(i).norm();
    data_scale += norm * (norm * xs + std::abs(level.b(i)));
    force_scale += norm * std::abs(level.A.row(i).dot(x) - level.b(i));
  }
  for (const DenseRow& row : level.rows) {
    const double v = row.c.dot(x);
    const double w = v < row.lower ? v - row.lower : (v > row.upper ? v - row.upper : 0.0);
    g += w * row.c.transpose();
    data_scale +=
        row.c.norm() * (row.c.norm() * xs + std::abs(std::isfinite(row.upper) ? row.upper : 0.0));
    force_scale += row.c.norm() * std::abs(w);
  }
  // Nullspace of the fixed rows.
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
  if (!fixed.empty()) {
    Eigen::MatrixXd E(static_cast<int>(fixed.size()), n);
    for (std::size_t i = 0; i < fixed.size(); ++i) E.row(static_cast<int>(i)) = fixed[i];
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(E, Eigen::ComputeFullV);
    int rank = 0;
    const auto& s = svd.singularValues();
    while (rank < s.size() && s(rank) > 1e-10 * std::max(1.0, s(0))) ++rank;
    Q = svd.matrixV().rightCols(n - rank);
  }
  if (Q.cols() == 0) return 0.0;
  Eigen::MatrixXd G(Q.cols(), static_cast<int>(at_bound.size()));
  for (std::size_t j = 0; j < at_bound.size(); ++j) {
    G.col(static_cast<int>(j)) = Q.transpose() * at_bound[j].transpose();
  }
  const Eigen::VectorXd target = -Q.transpose() * g;
  const Eigen::VectorXd lambda = at_bound.empty() ? Eigen::VectorXd() : testing::nnls(G, target);
  const Eigen::VectorXd defect = at_bound.empty() ? target : Eigen::VectorXd(target - G * lambda);
  return defect.norm() / (1e-9 * data_scale + 1e-6 * force_scale + 1e-300);
}

TEST(HlspSolverKkt, EveryLevelHasACertificateOnRandomProblems) {
  testing::RandomHierarchy generator(99u);
  int perturbed_rejected = 0;
  int perturbed_total = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto kind = static_cast<testing::RandomKind>(i % testing::kNumRandomKinds);
    const DenseHierarchy h = generator.make(kind, 8, i % 2 == 0);
    const HlspProblem problem = testing::make_problem(h);
    HlspSolver solver(problem.capacity());
    const HlspResult& result = solver.solve(problem);
    ASSERT_EQ(result.status, HlspStatus::kOptimal) << "problem " << i;
    for (int k = 0; k < static_cast<int>(h.levels.size()); ++k) {
      EXPECT_LT(kkt_defect(h, k, result.x), 1.0) << "problem " << i << " level " << k;
    }
    // The certificate must be able to fail: a perturbed x should break it at some level.
    if (i % 2 == 0) {
      const Eigen::VectorXd moved = result.x + 1e-3 * generator.gaussian_matrix(h.n, 1);
      bool rejected = false;
      for (int k = 0; k < static_cast<int>(h.levels.size()) && !rejected; ++k) {
        rejected = kkt_defect(h, k, moved) >= 1.0;
      }
      perturbed_rejected += rejected ? 1 : 0;
      ++perturbed_total;
    }
  }
  EXPECT_GT(perturbed_rejected, perturbed_total * 9 / 10);
}

DenseHierarchy dense_from(const HlspProblem& problem) {
  DenseHierarchy h;
  h.n = problem.num_variables();
  for (int k = 0; k < problem.num_levels(); ++k) {
    const HlspLevel& lv = problem.level(k);
    testing::DenseLevel level;
    level.A = lv.A();
    level.b = lv.b();
    for (int i = 0; i < lv.num_inequalities(); ++i) {
      level.rows.push_back({lv.C().row(i), lv.lower()(i), lv.upper()(i)});
    }
    for (int i = 0; i < lv.num_bounds(); ++i) {
      Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(h.n);
      c(lv.bound_index()(i)) = lv.bound_coefficient()(i);
      level.rows.push_back({c, lv.bound_lower()(i), lv.bound_upper()(i)});
    }
    h.levels.push_back(level);
  }
  return h;
}

TEST(HlspSolverKkt, EveryLevelHasACertificateOnShippedInstances) {
  const std::filesystem::path dir = std::filesystem::path(AHQP_SHARED_DIR) / "hlsp-problems";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " not found";
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    const auto instance = io::read_hlsp_problem(entry.path().string());
    if (instance.problem.num_variables() > 20) continue;  // the SVD-based check is slow there
    HlspSolver solver(instance.problem.capacity());
    const HlspResult& result = solver.solve(instance.problem);
    const DenseHierarchy h = dense_from(instance.problem);
    for (int k = 0; k < instance.problem.num_levels(); ++k) {
      EXPECT_LT(kkt_defect(h, k, result.x), 1.0) << entry.path().filename() << " level " << k;
    }
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace ahqp::solver
