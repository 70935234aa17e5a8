// Real-time behaviour of HlspSolver::solve(): no allocation (Eigen's malloc guard and a global
// operator new hook), with warm-started ticks whose row and level counts change; warm start gives
// the cold answer; the iteration cap returns a finite point with kIterationLimit.
#include "drifting_limits.hpp"
#include "random_hierarchy.hpp"
#include "reference_hlsp.hpp"

#include <ahqp/io/hlsp_json.hpp>
#include <ahqp/solver/hlsp_solver.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>

#include "../common/allocation_counter.hpp"

using ahqp::test_support::allocation_counts;

namespace ahqp::solver {
namespace {

/// Counts heap allocations (operator new and Eigen's own) inside a scope.
class AllocationGuard {
 public:
  AllocationGuard() : before_(allocation_counts()) {
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~AllocationGuard() { stop(); }
  long stop() {
    Eigen::internal::set_is_malloc_allowed(true);
    return (allocation_counts() - before_).cpp;
  }

 private:
  ahqp::test_support::AllocationCounts before_;
};

// A Panda-like stack (13 variables, 5 levels) whose ticks drift slowly, take the target level
// out and put it back, change the number of bound rows and sometimes use only 4 levels.
class DriftingStack {
 public:
  explicit DriftingStack(unsigned seed) : generator_(seed) {
    capacity_.num_variables = kN;
    capacity_.levels = {{0, 7, 13}, {6, 0, 0}, {6, 0, 0}, {7, 0, 0}, {kN, 0, 0}};
    J_ = generator_.gaussian_matrix(6, kN);
    T_ = generator_.gaussian_matrix(6, kN);
    P_ = generator_.gaussian_matrix(7, kN);
    G_ = generator_.gaussian_matrix(7, kN);
  }
  const HlspCapacity& capacity() const { return capacity_; }

  void fill(int tick, HlspProblem& problem) {
    const double t = 0.01 * tick;
    const bool target = (tick / 40) % 3 != 1;
    const int bounds = 13 - (tick / 25) % 4;
    problem.set_num_levels(tick % 50 == 49 ? 4 : 5);
    testing::fill_drifting_limits(t, bounds, G_, problem.level(0));
    HlspLevel& clik = problem.level(1);
    clik.resize(6, 0, 0);
    clik.A() = J_;
    for (int i = 0; i < 6; ++i) clik.b()(i) = std::sin(t + 0.5 * i);
    HlspLevel& goal = problem.level(2);
    goal.resize(target ? 6 : 0, 0, 0);
    if (target) {
      goal.A() = T_;
      for (int i = 0; i < 6; ++i) goal.b()(i) = 2.0 * std::cos(0.7 * t + i);
    }
    HlspLevel& posture = problem.level(3);
    posture.resize(7, 0, 0);
    posture.A() = P_;
    posture.b().setConstant(0.2 * std::sin(t));
    HlspLevel& regularisation = problem.level(4);
    regularisation.resize(kN, 0, 0);
    regularisation.A().setIdentity();
    regularisation.A() *= 0.01;
    regularisation.b().setZero();
  }

 private:
  static constexpr int kN = 13;
  testing::RandomHierarchy generator_;
  HlspCapacity capacity_;
  Eigen::MatrixXd J_, T_, P_, G_;
};

TEST(HlspSolverRealtime, WarmStartedTicksNeverAllocate) {
  DriftingStack stack(3u);
  HlspProblem problem(stack.capacity());
  HlspSolver solver(stack.capacity());
  std::vector<HlspProblem> ticks;
  for (int tick = 0; tick < 300; ++tick) {
    stack.fill(tick, problem);
    ticks.push_back(problem);  // prepared outside the guard
  }
  int active_ticks = 0;
  AllocationGuard guard;
  for (const HlspProblem& tick : ticks) {
    const HlspResult& result = solver.solve(tick);
    if (result.status != HlspStatus::kOptimal) break;
    active_ticks += result.levels[0].active_rows > 0 ? 1 : 0;
  }
  EXPECT_EQ(guard.stop(), 0);
  EXPECT_EQ(solver.result().status, HlspStatus::kOptimal);
  EXPECT_GT(active_ticks, 50);  // the limits are active often enough to exercise the active set
}

TEST(HlspSolverRealtime, InvalidInputAndLargeProblemsDoNotAllocate) {
  testing::RandomHierarchy generator(5u);
  testing::DenseHierarchy h;
  h.n = 60;
  for (int k = 0; k < 3; ++k) {
    testing::DenseLevel level;
    level.A = generator.gaussian_matrix(20, h.n);
    level.b = generator.gaussian_matrix(20, 1);
    for (int i = 0; i < 30; ++i) {
      testing::DenseRow row{generator.gaussian_matrix(1, h.n), -1.0, 1.0};
      level.rows.push_back(row);
    }
    h.levels.push_back(level);
  }
  HlspProblem problem = testing::make_problem(h);
  HlspSolver solver(problem.capacity());
  {
    AllocationGuard guard;
    solver.solve(problem);
    solver.solve(problem);
    EXPECT_EQ(guard.stop(), 0);
  }
  EXPECT_EQ(solver.result().status, HlspStatus::kOptimal);
  problem.level(1).A()(2, 3) = std::numeric_limits<double>::quiet_NaN();
  AllocationGuard guard;
  const HlspResult& result = solver.solve(problem);
  EXPECT_EQ(guard.stop(), 0);
  EXPECT_EQ(result.status, HlspStatus::kInvalidInput);
}

TEST(HlspSolverRealtime, WarmStartGivesTheColdAnswer) {
  DriftingStack stack(8u);
  HlspProblem problem(stack.capacity());
  HlspSolver warm(stack.capacity());
  HlspSettings cold_settings;
  cold_settings.warm_start = false;
  HlspSolver cold(stack.capacity(), cold_settings);
  for (int tick = 0; tick < 300; ++tick) {
    stack.fill(tick, problem);
    const HlspResult& a = warm.solve(problem);
    const HlspResult& b = cold.solve(problem);
    ASSERT_EQ(a.status, HlspStatus::kOptimal);
    ASSERT_EQ(b.status, HlspStatus::kOptimal);
    // The regularisation level makes x unique.
    EXPECT_LE((a.x - b.x).lpNorm<Eigen::Infinity>(), 1e-9) << "tick " << tick;
    for (int k = 0; k < problem.num_levels(); ++k) {
      EXPECT_NEAR(a.levels[k].violation, b.levels[k].violation, 1e-9) << "tick " << tick;
    }
  }
}

TEST(HlspSolverRealtime, WarmStartOnPandaReachMatchesTheReference) {
  const std::filesystem::path file =
      std::filesystem::path(AHQP_SHARED_DIR) / "hlsp-problems/sequences/panda-reach.json";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " not found";
  const io::HlspSequence sequence = io::read_hlsp_sequence(file.string());
  HlspSolver solver(sequence.capacity);
  int warm_cheaper = 0;
  for (const io::HlspTick& tick : sequence.ticks) {
    const HlspResult& result = solver.solve(tick.problem);
    ASSERT_EQ(result.status, HlspStatus::kOptimal);
    const double scale = std::max(1.0, tick.reference.x.lpNorm<Eigen::Infinity>());
    ASSERT_LE((result.x - tick.reference.x).lpNorm<Eigen::Infinity>(), 1e-6 * scale);
    warm_cheaper += result.iterations == 0 ? 1 : 0;
  }
  // Consecutive ticks differ little: most need no active-set change at all.
  EXPECT_GT(warm_cheaper, static_cast<int>(sequence.ticks.size()) * 3 / 4);
}

TEST(HlspSolverRealtime, IterationCapReturnsAFinitePointAndSaysSo) {
  testing::RandomHierarchy generator(21u);
  int capped = 0;
  for (int i = 0; i < 500; ++i) {
    const testing::DenseHierarchy h = generator.make(testing::RandomKind::kConflicting, 6, true);
    const HlspProblem problem = testing::make_problem(h);
    HlspSettings settings;
    settings.max_iterations = 1;
    HlspSolver solver(problem.capacity(), settings);
    const HlspResult& result = solver.solve(problem);
    ASSERT_TRUE(result.x.allFinite());
    HlspSolver exact(problem.capacity());
    const int needed = exact.solve(problem).iterations;
    if (needed >= 1) {
      EXPECT_EQ(result.status, HlspStatus::kIterationLimit) << "problem " << i;
      ++capped;
    } else {
      EXPECT_EQ(result.status, HlspStatus::kOptimal);
    }
    for (int k = 0; k < result.num_levels; ++k) {
      EXPECT_TRUE(std::isfinite(result.levels[k].violation));
      // The reported violation is the one the returned x has.
      EXPECT_NEAR(result.levels[k].violation, testing::dense_violation(h.levels[k], result.x),
                  1e-9 * (1.0 + result.levels[k].violation));
    }
  }
  EXPECT_GT(capped, 50);
}

}  // namespace
}  // namespace ahqp::solver
