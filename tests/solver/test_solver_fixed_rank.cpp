// The directions each level fixes (LevelReport::rank) on stacks whose last level holds at least
// n rows, the case of a whole-body stack's final regularisation: there the solver may certify from
// the rows' Gram matrix that they fix everything (docs/solver.md, "Fixed rows that span all
// directions") instead of projecting them and running their pivoted QR. Checked against an SVD
// of the stacked rows: full-rank rows (the certificate holds), rank-deficient ones (it must fail
// and the QR decide), nearly rank-deficient ones (full rank, but below the certificate's margin),
// rows of very different scales, and a level after a level that fixed every direction. With
// loose limits, x is compared with the closed-form cascade of pseudo-inverses; every warm solve
// runs without allocating.
#include "../common/allocation_counter.hpp"
#include "dense_hierarchy.hpp"
#include "random_hierarchy.hpp"

#include <ahqp/solver/hlsp_solver.hpp>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <cmath>
#include <iterator>
#include <string>

namespace ahqp::solver {
namespace {

using testing::DenseHierarchy;
using testing::DenseLevel;
using testing::DenseRow;

enum class LastLevel { kFullRank, kRankDeficient, kNearlyDeficient, kFollowedByAnother };

// Rank of the rows of M, each scaled to unit norm (as the solver weighs them).
int normalised_rank(const Eigen::MatrixXd& M) {
  if (M.rows() == 0) return 0;
  Eigen::MatrixXd N = M;
  for (int i = 0; i < N.rows(); ++i) N.row(i) /= N.row(i).norm();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(N);
  const auto& s = svd.singularValues();
  int rank = 0;
  while (rank < s.size() && s(rank) > 1e-9 * s(0)) ++rank;
  return rank;
}

Eigen::MatrixXd stack(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd out(a.rows() + b.rows(), b.cols());
  out << a, b;
  return out;
}

struct Case {
  DenseHierarchy h;
  bool x_unique = false;
};

Case make_case(testing::RandomHierarchy& random, int n, LastLevel kind, double limit) {
  Case out;
  out.h.n = n;
  DenseLevel limits;
  for (int j = 0; j < n; ++j) {
    DenseRow row{Eigen::RowVectorXd::Unit(n, j), -limit, limit};
    limits.rows.push_back(row);
  }
  for (int i = 0; i < n / 2; ++i) {
    limits.rows.push_back(DenseRow{random.gaussian_matrix(1, n), -limit, limit});
  }
  limits.A.resize(0, n);
  limits.b.resize(0);
  out.h.levels.push_back(limits);
  DenseLevel task;
  task.A = random.gaussian_matrix(n / 3, n);
  task.b = random.gaussian_matrix(n / 3, 1);
  out.h.levels.push_back(task);
  const int m = n + 3;
  DenseLevel last;
  switch (kind) {
    case LastLevel::kRankDeficient: {
      // Rows in a subspace of dimension n − 5 that holds the task's rows: with them they leave
      // 5 directions free.
      Eigen::MatrixXd span(n - 5, n);
      span << task.A, random.gaussian_matrix(n - 5 - static_cast<int>(task.A.rows()), n);
      last.A = random.gaussian_matrix(m, n - 5) * span;
      break;
    }
    case LastLevel::kNearlyDeficient: {
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(random.gaussian_matrix(m, n),
                                            Eigen::ComputeThinU | Eigen::ComputeThinV);
      Eigen::VectorXd s = Eigen::VectorXd::Ones(n);
      s(n - 1) = 1e-7;  // above the rank tolerance, below the certificate's 1e-4
      last.A = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
      break;
    }
    default:
      last.A = random.gaussian_matrix(m, n);
  }
  // Rows of very different scales: the rank is relative to each row's own norm. (Not on the
  // nearly deficient rows, whose solution would then be too ill-conditioned to compare.)
  if (kind != LastLevel::kNearlyDeficient) {
    for (int i = 0; i < m; ++i)
      last.A.row(i) *= std::pow(10.0, 3.0 * (2.0 * random.uniform() - 1.0));
  }
  last.b = last.A * random.gaussian_matrix(n, 1) + 0.1 * random.gaussian_matrix(m, 1);
  out.h.levels.push_back(last);
  if (kind == LastLevel::kFollowedByAnother) {
    DenseLevel after;
    after.A = random.gaussian_matrix(4, n);
    after.b = random.gaussian_matrix(4, 1);
    out.h.levels.push_back(after);
  }
  out.x_unique = kind != LastLevel::kRankDeficient;
  return out;
}

// x of the cascade of equality levels (the limits loose enough not to matter).
Eigen::VectorXd cascade(const DenseHierarchy& h) {
  const int n = h.n;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(n, n);
  for (const DenseLevel& level : h.levels) {
    if (level.A.rows() == 0 || N.cols() == 0) continue;
    const Eigen::MatrixXd AN = level.A * N;
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(AN);
    cod.setThreshold(1e-10);
    x += N * cod.solve(level.b - level.A * x);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(AN, Eigen::ComputeFullV);
    int rank = 0;
    while (rank < svd.singularValues().size() &&
           svd.singularValues()(rank) > 1e-10 * svd.singularValues()(0))
      ++rank;
    N = Eigen::MatrixXd(N * svd.matrixV().rightCols(N.cols() - rank));
  }
  return x;
}

// One solve and the heap allocations it made (Eigen's own allowed only on the first, cold tick).
const HlspResult& solve_counting(HlspSolver& solver, const HlspProblem& problem, bool cold,
                                 long& allocations) {
  const auto before = test_support::allocation_counts();
  Eigen::internal::set_is_malloc_allowed(cold);
  const HlspResult& result = solver.solve(problem);
  Eigen::internal::set_is_malloc_allowed(true);
  const auto counted = test_support::allocation_counts() - before;
  allocations = counted.cpp + counted.c;
  return result;
}

TEST(HlspSolverFixedRank, LevelRanksMatchAnSvdOfTheFixedRows) {
  testing::RandomHierarchy random(17u);
  int cases = 0;
  for (int n : {20, 32, 48}) {
    for (LastLevel kind : {LastLevel::kFullRank, LastLevel::kRankDeficient,
                           LastLevel::kNearlyDeficient, LastLevel::kFollowedByAnother}) {
      for (double limit : {1e3, 0.3}) {
        const Case c = make_case(random, n, kind, limit);
        const HlspProblem problem = testing::make_problem(c.h);
        HlspSolver solver(problem.capacity());
        solver.solve(problem);  // cold, sizes the warm start
        const auto before = test_support::allocation_counts();
        Eigen::internal::set_is_malloc_allowed(false);
        const HlspResult& result = solver.solve(problem);  // warm
        Eigen::internal::set_is_malloc_allowed(true);
        const auto allocations = test_support::allocation_counts() - before;
        const std::string what = "n " + std::to_string(n) + ", kind " +
                                 std::to_string(static_cast<int>(kind)) + ", limit " +
                                 std::to_string(limit);
        EXPECT_EQ(allocations.cpp + allocations.c, 0) << what;
        ASSERT_EQ(result.status, HlspStatus::kOptimal) << what;
        // Level 0 (inequalities inside their limits at x = 0) fixes nothing; each equality
        // level fixes what its rows add to the rank of the rows above it.
        Eigen::MatrixXd above(0, n);
        EXPECT_EQ(result.levels[0].rank, 0) << what;
        for (std::size_t k = 1; k < c.h.levels.size(); ++k) {
          const Eigen::MatrixXd with = stack(above, c.h.levels[k].A);
          const int expected = normalised_rank(with) - normalised_rank(above);
          EXPECT_EQ(result.levels[k].rank, expected) << what << ", level " << k;
          above = with;
        }
        if (kind == LastLevel::kFollowedByAnother) {
          EXPECT_EQ(result.levels[3].rank, 0) << what;
        }
        if (limit > 100.0 && c.x_unique) {
          const Eigen::VectorXd x = cascade(c.h);
          ASSERT_LT(x.lpNorm<Eigen::Infinity>(), 0.5 * limit) << what;  // the limits are loose
          EXPECT_LT((result.x - x).lpNorm<Eigen::Infinity>(),
                    1e-7 * std::max(1.0, x.lpNorm<Eigen::Infinity>()))
              << what;
        }
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 24);
}

// The certificate kept across ticks (docs/solver.md, "Certificates across ticks"): along a
// sequence whose last level's rows drift from a full-rank set F0 to F1 = F0 (I − v vᵀ), with v a
// unit direction the task above leaves free (so with F1 the two levels leave v free), and back
// to F0 in one jump, every tick's ranks must match an SVD of that tick's rows, whether a kept
// certificate or a factorisation decided them. The certificate must serve the tick after the
// first (the rows moved by a thousandth of the way) and never a rank-deficient tick. Rows scaled by
// 10^±3 (the certificate is on the normalised rows); the warm solves allocate nothing.
TEST(HlspSolverFixedRank, CertificateKeptAcrossTicksFollowsTheRows) {
  testing::RandomHierarchy random(29u);
  int certified = 0;
  int ticks = 0;
  for (int n : {12, 32, 48}) {  // 12: 8 free directions at the last level
    const Case c = make_case(random, n, LastLevel::kFullRank, 1e3);
    DenseHierarchy h = c.h;
    const Eigen::MatrixXd F0 = h.levels[2].A;
    const Eigen::MatrixXd& task = h.levels[1].A;
    Eigen::JacobiSVD<Eigen::MatrixXd> task_svd(task, Eigen::ComputeFullV);
    const Eigen::VectorXd v = task_svd.matrixV().col(n - 1);  // task · v = 0
    ASSERT_LT((task * v).norm(), 1e-10 * task.norm());
    const Eigen::MatrixXd F1 = F0 - (F0 * v) * v.transpose();
    const Eigen::VectorXd b0 = h.levels[2].b;
    HlspProblem problem = testing::make_problem(h);
    HlspSolver solver(problem.capacity());
    // The way from F0 to F1 (0 to 1), slowly at first as a sequence of ticks drifts, then a
    // jump back to F0.
    const double way[] = {0.0, 1e-3, 2e-3,  4e-3, 1e-2, 3e-2, 0.1, 0.3, 0.6,
                          0.9, 0.99, 0.999, 1.0,  1.0,  0.0,  0.0, 1e-3};
    for (int t = 0; t < static_cast<int>(std::size(way)); ++t) {
      const double s = way[t];
      h.levels[2].A = F0 + s * (F1 - F0);
      h.levels[2].b = b0 + 1e-3 * t * Eigen::VectorXd::Ones(b0.size());
      testing::fill_problem(h, problem);
      long allocations = 0;
      const HlspResult& result = solve_counting(solver, problem, t == 0, allocations);
      const std::string what = "n " + std::to_string(n) + ", tick " + std::to_string(t);
      if (t > 0) EXPECT_EQ(allocations, 0) << what;
      ASSERT_EQ(result.status, HlspStatus::kOptimal) << what;
      const Eigen::MatrixXd above = h.levels[1].A;
      const int expected = normalised_rank(stack(above, h.levels[2].A)) - normalised_rank(above);
      EXPECT_EQ(result.levels[2].rank, expected) << what;
      EXPECT_EQ(expected, s == 1.0 ? n - 1 - static_cast<int>(above.rows())
                                   : n - static_cast<int>(above.rows()))
          << what;
      if (expected < n - static_cast<int>(above.rows())) {
        EXPECT_FALSE(result.levels[2].rank_certified) << what;
      } else if (const Eigen::VectorXd x = cascade(h); x.lpNorm<Eigen::Infinity>() < 500.0) {
        // (Near F1 the unconstrained x grows beyond the limits, which then decide it.)
        EXPECT_LT((result.x - x).lpNorm<Eigen::Infinity>(),
                  1e-7 * std::max(1.0, x.lpNorm<Eigen::Infinity>()))
            << what;
      }
      // The first tick makes the certificate, the next one uses it.
      if (t == 1) EXPECT_TRUE(result.levels[2].rank_certified) << what;
      EXPECT_FALSE(result.levels[0].rank_certified || result.levels[1].rank_certified) << what;
      certified += result.levels[2].rank_certified ? 1 : 0;
      ++ticks;
    }
  }
  EXPECT_EQ(ticks, 51);  // 17 a size
  EXPECT_GE(certified, 6);
}

// The rank-deficient rows nearest to those a certificate was made for (Eckart–Young: the
// normalised rows less their smallest singular triple) must not be certified, whatever the drift
// budget: the level right below the limits (all n directions free) so that its rank is the rank of
// its own rows. The rows it was made for, after that tick, still are.
TEST(HlspSolverFixedRank, NearestDeficientRowsAreNotCertified) {
  testing::RandomHierarchy random(31u);
  for (int n : {10, 24, 40}) {
    Case c = make_case(random, n, LastLevel::kFullRank, 1e3);
    DenseHierarchy h = c.h;
    h.levels.erase(h.levels.begin() + 1);  // limits, then the n + 3 rows
    const Eigen::MatrixXd F0 = h.levels[1].A;
    const Eigen::VectorXd norms = F0.rowwise().norm();
    const Eigen::MatrixXd unit = norms.cwiseInverse().asDiagonal() * F0;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(unit, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::MatrixXd nearest =
        norms.asDiagonal() * (unit - svd.singularValues()(n - 1) * svd.matrixU().col(n - 1) *
                                         svd.matrixV().col(n - 1).transpose());
    HlspProblem problem = testing::make_problem(h);
    HlspSolver solver(problem.capacity());
    const Eigen::MatrixXd* rows[] = {&F0, &F0, &nearest, &F0};
    for (int t = 0; t < 4; ++t) {
      h.levels[1].A = *rows[t];
      testing::fill_problem(h, problem);
      const HlspResult& result = solver.solve(problem);
      const std::string what = "n " + std::to_string(n) + ", tick " + std::to_string(t);
      ASSERT_EQ(result.status, HlspStatus::kOptimal) << what;
      EXPECT_EQ(result.levels[1].rank, normalised_rank(h.levels[1].A)) << what;
      EXPECT_EQ(result.levels[1].rank, t == 2 ? n - 1 : n) << what;
      EXPECT_EQ(result.levels[1].rank_certified, t == 1 || t == 3) << what;
    }
  }
}

// Above the sizes where the Gram test's Eigen products keep their buffers on the stack (n = 128
// on: main allocated 10 times in these 5 warm solves), the level's rank is decided without
// allocating, and still matches an SVD; rows that move enough to need a decision every tick.
TEST(HlspSolverFixedRank, LargeWarmSolvesDoNotAllocate) {
  testing::RandomHierarchy random(37u);
  const int n = 136;
  const Case c = make_case(random, n, LastLevel::kFullRank, 1e3);
  DenseHierarchy h = c.h;
  const Eigen::MatrixXd F0 = h.levels[2].A;
  const Eigen::MatrixXd drift = random.gaussian_matrix(static_cast<int>(F0.rows()), n);
  HlspProblem problem = testing::make_problem(h);
  HlspSolver solver(problem.capacity());
  for (int t = 0; t < 6; ++t) {
    h.levels[2].A = F0 + 0.05 * t * drift;
    testing::fill_problem(h, problem);
    long allocations = 0;
    const HlspResult& result = solve_counting(solver, problem, t == 0, allocations);
    const std::string what = "tick " + std::to_string(t);
    if (t > 0) EXPECT_EQ(allocations, 0) << what;
    ASSERT_EQ(result.status, HlspStatus::kOptimal) << what;
    const Eigen::MatrixXd above = h.levels[1].A;
    EXPECT_EQ(result.levels[2].rank,
              normalised_rank(stack(above, h.levels[2].A)) - normalised_rank(above))
        << what;
  }
}

}  // namespace
}  // namespace ahqp::solver
