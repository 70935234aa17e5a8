// The hard factorisation kept across level transitions (HlspSettings::keep_factorisation,
// docs/solver.md "Kept factorisation") against solves that factorise every level afresh: along
// drifting, warm-started sequences with many active-set changes, the kept solve, the same solver
// with keep_factorisation = false, and a cold solve of a fresh solver give the same x (unique:
// the last level regularises) within 1e-9, and the kept solve never allocates.
#include <ahqp/solver/hlsp_solver.hpp>

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <random>

#include "../common/allocation_counter.hpp"
#include "dense_hierarchy.hpp"

namespace {

using ahqp::solver::HlspProblem;
using ahqp::solver::HlspResult;
using ahqp::solver::HlspSettings;
using ahqp::solver::HlspSolver;
using ahqp::solver::HlspStatus;
using ahqp::solver::testing::DenseHierarchy;
using ahqp::solver::testing::DenseLevel;
using ahqp::solver::testing::DenseRow;
using ahqp::solver::testing::kInf;

// A stack like a robot's, with levels that fix few rows (so that their transitions keep the
// factorisation) between levels that fix many: limits (bounds and general rows), a small task,
// soft inequalities that the tasks push against, a second small task, a large task, and a
// regularisation that makes x unique.
struct DriftingStack {
  DenseHierarchy base;
  std::vector<Eigen::VectorXd> phase;  // per level, per row
  double amplitude = 1.0;

  DenseHierarchy at(int tick) const {
    DenseHierarchy h = base;
    const double t = 0.07 * tick;
    // Every 40 ticks the targets jump: many active-set changes at once.
    const double jump = (tick / 40) % 2 == 0 ? 1.0 : -1.0;
    for (std::size_t k = 0; k < h.levels.size(); ++k) {
      DenseLevel& level = h.levels[k];
      const Eigen::VectorXd& p = phase[k];
      for (int i = 0; i < level.b.size(); ++i) {
        if (k + 1 < h.levels.size()) level.b(i) += amplitude * (std::sin(t + p(i)) + 0.5 * jump);
      }
      for (std::size_t i = 0; i < level.rows.size(); ++i) {
        const double shift = 0.3 * std::sin(0.5 * t + p(static_cast<int>(level.b.size() + i)));
        DenseRow& row = level.rows[i];
        if (std::isfinite(row.lower)) row.lower += shift;
        if (std::isfinite(row.upper)) row.upper += shift;
      }
    }
    return h;
  }
};

DriftingStack make_stack(std::mt19937& rng, bool dependent) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto gaussian = [&](int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) m(i, j) = normal(rng);
    return m;
  };
  auto count = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  DriftingStack s;
  const int n = count(8, 20);
  s.base.n = n;
  s.amplitude = 1.0 + 2.0 * uniform(rng);
  DenseLevel limits;
  limits.A.resize(0, n);
  limits.b.resize(0);
  for (int j = 0; j < n; ++j) {
    DenseRow row;
    row.c = Eigen::RowVectorXd::Zero(n);
    row.c(j) = 1.0;
    row.lower = -0.4 - 0.6 * uniform(rng);
    row.upper = 0.4 + 0.6 * uniform(rng);
    limits.rows.push_back(row);
  }
  for (int i = 0; i < n / 2; ++i) {
    DenseRow row;
    row.c = gaussian(1, n);
    const double width = (0.5 + uniform(rng)) * row.c.norm();
    row.lower = uniform(rng) < 0.3 ? -kInf : -width;
    row.upper = width;
    limits.rows.push_back(row);
  }
  s.base.levels.push_back(limits);
  auto task = [&](int rows) {
    DenseLevel level;
    level.A = gaussian(rows, n);
    level.b = gaussian(rows, 1);
    return level;
  };
  s.base.levels.push_back(task(count(1, 4)));
  DenseLevel soft;
  soft.A.resize(0, n);
  soft.b.resize(0);
  for (int i = 0; i < count(3, n); ++i) {
    DenseRow row;
    row.c = gaussian(1, n);
    const double centre = 0.5 * normal(rng) * row.c.norm();
    const double width = uniform(rng) < 0.2 ? 0.0 : 0.3 * uniform(rng) * row.c.norm();
    row.lower = centre - width;
    row.upper = uniform(rng) < 0.3 ? kInf : centre + width;
    soft.rows.push_back(row);
  }
  s.base.levels.push_back(soft);
  DenseLevel second = task(count(1, 4));
  if (dependent) {
    // Rows the hard rows span: a limit row itself, a combination of two, a repeated row. Fixing
    // them can leave a hard row dependent or leave a fixed row no free column.
    // The limits' rows: bounds on x_0 and x_1 (often active), then the first general row.
    const std::vector<DenseRow>& limit = s.base.levels[0].rows;
    second.A.row(0) = limit[0].c;
    if (second.A.rows() > 1)
      second.A.row(1) = limit[1].c + 0.5 * limit[static_cast<std::size_t>(n)].c;
    if (second.A.rows() > 2) second.A.row(2) = 2.0 * second.A.row(0);
  }
  s.base.levels.push_back(second);
  s.base.levels.push_back(task(count(n / 3, n)));
  DenseLevel regularisation;
  regularisation.A = Eigen::MatrixXd::Identity(n, n) * (0.1 + 0.9 * uniform(rng));
  regularisation.b = Eigen::VectorXd::Zero(n);
  s.base.levels.push_back(regularisation);
  for (const DenseLevel& level : s.base.levels) {
    Eigen::VectorXd p(level.b.size() + static_cast<int>(level.rows.size()));
    for (int i = 0; i < p.size(); ++i) p(i) = 6.283 * uniform(rng);
    s.phase.push_back(p);
  }
  return s;
}

double max_abs(const Eigen::VectorXd& v) {
  return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff();
}

void check_drifting_sequences(bool dependent, unsigned seed) {
  constexpr int kStacks = 16;
  constexpr int kTicks = 160;
  std::mt19937 rng(seed);
  int kept_levels = 0;
  long changes = 0;
  long allocations = 0;
  double worst = 0.0;
  int solved = 0;
  for (int s = 0; s < kStacks; ++s) {
    const DriftingStack stack = make_stack(rng, dependent);
    const DenseHierarchy first = stack.at(0);
    HlspProblem problem = ahqp::solver::testing::make_problem(first);
    HlspSettings keep;
    HlspSettings refactorise;
    refactorise.keep_factorisation = false;
    HlspSettings cold;
    cold.warm_start = false;
    HlspSolver kept_solver(problem.capacity(), keep);
    HlspSolver refactorising_solver(problem.capacity(), refactorise);
    HlspSolver cold_solver(problem.capacity(), cold);
    for (int tick = 0; tick < kTicks; ++tick) {
      ahqp::solver::testing::fill_problem(stack.at(tick), problem);
      const long before = ahqp::test_support::allocation_counts().cpp;
      const HlspResult& kept = kept_solver.solve(problem);
      allocations += ahqp::test_support::allocation_counts().cpp - before;
      const HlspResult& fresh = refactorising_solver.solve(problem);
      const HlspResult& reference = cold_solver.solve(problem);
      ASSERT_EQ(kept.status, HlspStatus::kOptimal) << "stack " << s << " tick " << tick;
      ASSERT_EQ(reference.status, HlspStatus::kOptimal) << "stack " << s << " tick " << tick;
      ASSERT_EQ(fresh.status, HlspStatus::kOptimal) << "stack " << s << " tick " << tick;
      const double scale = std::max(1.0, max_abs(reference.x));
      const double error = max_abs(kept.x - reference.x) / scale;
      worst = std::max(worst, error);
      EXPECT_LE(error, 1e-9) << "stack " << s << " tick " << tick;
      EXPECT_LE(max_abs(fresh.x - reference.x) / scale, 1e-9) << "stack " << s << " tick " << tick;
      for (int k = 0; k < kept.num_levels; ++k) {
        const double v = reference.levels[k].violation;
        EXPECT_LE(std::abs(kept.levels[k].violation - v), 1e-9 * (1.0 + v))
            << "stack " << s << " tick " << tick << " level " << k;
        EXPECT_FALSE(fresh.levels[k].kept_factorisation);
        EXPECT_FALSE(reference.levels[k].kept_factorisation);
        kept_levels += kept.levels[k].kept_factorisation ? 1 : 0;
      }
      changes += kept.iterations;
      ++solved;
    }
  }
  std::printf(
      "%d ticks, %d levels started from a kept factorisation, %ld active-set changes, "
      "largest relative x difference %.2e\n",
      solved, kept_levels, changes, worst);
  EXPECT_EQ(allocations, 0);
  // The path under test must have run, with many active-set changes around it.
  EXPECT_GE(kept_levels, solved / 2);
  EXPECT_GE(changes, 2 * solved);
}

TEST(HlspSolverKeptFactorisation, DriftingSequencesMatchFromScratchSolves) {
  check_drifting_sequences(false, 20261222u);
}

// The second small task holds rows in the span of the hard rows, so that the kept path also meets
// hard rows that become dependent and fixed rows without a free column.
TEST(HlspSolverKeptFactorisation, RowsThatDependOnTheHardRowsToo) {
  check_drifting_sequences(true, 20261223u);
}

}  // namespace
