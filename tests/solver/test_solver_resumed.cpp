// HlspSolver::solve_resumed(): a solve that continues from another solver's state after the
// levels two problems share reaches the same optimum as a solve of its own. Checked against the
// enumerating reference on random pairs, against separate solves along a drifting Panda-like
// stack (no allocation), and for every case that must fall back to a plain solve.
#include "drifting_limits.hpp"
#include "random_hierarchy.hpp"
#include "reference_hlsp.hpp"

#include <ahqp/solver/hlsp_solver.hpp>

#include <gtest/gtest.h>

#include <cstdio>

#include "../common/allocation_counter.hpp"

namespace ahqp::solver {
namespace {

using testing::DenseHierarchy;
using testing::RandomKind;

// `h` with the levels from `first` on changed: new right-hand sides, shifted bounds, and
// perturbed equality rows except those of a final regularisation level (which keep x unique).
DenseHierarchy change_levels_below(const DenseHierarchy& h, int first, bool regularised,
                                   testing::RandomHierarchy& generator) {
  DenseHierarchy changed = h;
  for (std::size_t k = static_cast<std::size_t>(first); k < changed.levels.size(); ++k) {
    testing::DenseLevel& level = changed.levels[k];
    level.b = generator.gaussian_matrix(static_cast<int>(level.b.size()), 1);
    if (!(regularised && k + 1 == changed.levels.size()))
      level.A += 0.3 * generator.gaussian_matrix(static_cast<int>(level.A.rows()), h.n);
    for (testing::DenseRow& row : level.rows) {
      const double shift = generator.uniform(-0.5, 0.5);
      row.lower += shift;  // ±inf stays infinite
      row.upper += shift;
    }
  }
  return changed;
}

TEST(HlspSolverResumed, RandomPairsGiveThePlainSolveAndTheReferenceOptimum) {
  constexpr int kPairs = 10000;
  testing::RandomHierarchy generator(20261222u);
  int resumed = 0;
  int off_reference = 0;
  int budget_cases = 0;
  int limited = 0;  // budget cases that end at the iteration limit
  for (int i = 0; i < kPairs; ++i) {
    const auto kind = static_cast<RandomKind>(i % testing::kNumRandomKinds);
    const bool regularise = (i / testing::kNumRandomKinds) % 2 == 0;
    const DenseHierarchy a = generator.make(kind, 4, regularise);
    const int levels = static_cast<int>(a.levels.size());
    if (levels < 2) continue;
    const int shared = generator.uniform_int(1, levels - 1);
    const DenseHierarchy b = change_levels_below(a, shared, regularise, generator);
    const HlspProblem problem_a = testing::make_problem(a);
    const HlspProblem problem_b = testing::make_problem(b);
    HlspSolver first(problem_a.capacity());
    HlspSolver second(problem_b.capacity());
    HlspSolver alone(problem_b.capacity());
    const HlspResult& result_a = first.solve(problem_a, shared);
    // Keeping the state changes nothing in the solve that keeps it.
    ASSERT_EQ(result_a.x, alone.solve(problem_a).x) << "pair " << i;
    const HlspResult& result_b = second.solve_resumed(problem_b, first);
    if (result_a.status == HlspStatus::kOptimal) {
      EXPECT_EQ(result_b.resumed_levels, shared) << "pair " << i;
    }
    resumed += result_b.resumed_levels > 0 ? 1 : 0;
    // Both solve the shared levels cold from the same rows, so the resumed solve is the plain
    // one number for number: nothing it starts from is missing or stale.
    alone.reset_warm_start();
    const HlspResult& plain_b = alone.solve(problem_b);
    ASSERT_EQ(result_b.x, plain_b.x) << "pair " << i << ", " << shared << " of " << levels;
    ASSERT_EQ(result_b.status, plain_b.status) << "pair " << i;
    for (int k = 0; k < levels; ++k) {
      EXPECT_EQ(result_b.levels[k].violation, plain_b.levels[k].violation) << "pair " << i;
      EXPECT_EQ(result_b.levels[k].rank, plain_b.levels[k].rank) << "pair " << i;
    }
    // The shared levels' active-set changes count against the resumed solve's budget: with the
    // budget the plain solve needs, and one less, both end alike.
    for (const int budget : {plain_b.iterations + 1, plain_b.iterations}) {
      if (budget < 1) continue;
      HlspSettings capped;
      capped.max_iterations = budget;
      HlspSolver capped_first(problem_a.capacity(), capped);
      HlspSolver capped_second(problem_b.capacity(), capped);
      HlspSolver capped_alone(problem_b.capacity(), capped);
      capped_first.solve(problem_a, shared);
      const HlspResult& resumed_capped = capped_second.solve_resumed(problem_b, capped_first);
      const HlspResult& plain_capped = capped_alone.solve(problem_b);
      if (resumed_capped.resumed_levels == 0) continue;
      ++budget_cases;
      limited += plain_capped.status == HlspStatus::kIterationLimit ? 1 : 0;
      ASSERT_EQ(resumed_capped.status, plain_capped.status)
          << "pair " << i << ", budget " << budget;
      ASSERT_EQ(resumed_capped.x, plain_capped.x) << "pair " << i << ", budget " << budget;
    }
    // The independent check. These perturbed pairs include badly scaled levels whose optimum is
    // flat within the tolerance, where solver and reference may pick points a rounding apart in
    // a higher level and so differ in a lower one; HlspSolverRandom bounds those for the solver.
    const std::string why =
        testing::compare_with_reference(b, result_b, testing::reference_solve(b), regularise);
    if (!why.empty()) {
      ++off_reference;
      std::printf("pair %d (kind %d, %d of %d levels shared): %s\n", i, static_cast<int>(kind),
                  shared, levels, why.c_str());
    }
  }
  EXPECT_LE(off_reference, kPairs / 1000);
  EXPECT_GT(limited, kPairs / 20);
  EXPECT_GT(budget_cases - limited, kPairs / 20);
  EXPECT_GT(resumed, kPairs / 2);
}

// Two problems of a Panda-like stack (13 variables) that share their limit and CLIK levels and
// differ in the target level, as during a stack transition, drifting from tick to tick.
class TransitionPair {
 public:
  explicit TransitionPair(unsigned seed) {
    testing::RandomHierarchy generator(seed);
    J_ = generator.gaussian_matrix(6, 13);
    T_ = generator.gaussian_matrix(6, 13);
    G_ = generator.gaussian_matrix(7, 13);
    capacity_.num_variables = 13;
    capacity_.levels = {{0, 7, 13}, {6, 0, 0}, {6, 0, 0}, {13, 0, 0}};
  }
  const HlspCapacity& capacity() const { return capacity_; }

  void fill(int tick, HlspProblem& with_target, HlspProblem& without) const {
    const double t = 0.01 * tick;
    for (HlspProblem* problem : {&with_target, &without}) {
      problem->set_num_levels(4);
      testing::fill_drifting_limits(t, 13, G_, problem->level(0));
      HlspLevel& clik = problem->level(1);
      clik.resize(6, 0, 0);
      clik.A() = J_;
      for (int i = 0; i < 6; ++i) clik.b()(i) = std::sin(t + 0.5 * i);
      HlspLevel& regularisation = problem->level(3);
      regularisation.resize(13, 0, 0);
      regularisation.A().setIdentity();
      regularisation.A() *= 0.01;
      regularisation.b().setZero();
    }
    HlspLevel& target = with_target.level(2);
    target.resize(6, 0, 0);
    target.A() = T_;
    for (int i = 0; i < 6; ++i) target.b()(i) = 2.0 * std::cos(0.7 * t + i);
    HlspLevel& yield = without.level(2);  // a different task in the same level
    yield.resize(6, 0, 0);
    yield.A() = T_;
    yield.b().setConstant(-0.5 * std::sin(t));
  }

 private:
  Eigen::MatrixXd J_, T_, G_;
  HlspCapacity capacity_;
};

TEST(HlspSolverResumed, DriftingTransitionMatchesSeparateSolvesWithoutAllocating) {
  const TransitionPair pair(7u);
  const HlspCapacity& capacity = pair.capacity();
  std::vector<HlspProblem> with_target(400, HlspProblem(capacity));
  std::vector<HlspProblem> without(400, HlspProblem(capacity));
  for (int tick = 0; tick < 400; ++tick) pair.fill(tick, with_target[tick], without[tick]);
  HlspSolver first(capacity), second(capacity), alone(capacity);
  int resumed = 0, active = 0;
  double worst = 0.0;
  const auto before = test_support::allocation_counts();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int tick = 0; tick < 400; ++tick) {
    const HlspResult& a = first.solve(with_target[tick], 2);
    const HlspResult& b = second.solve_resumed(without[tick], first);
    const HlspResult& c = alone.solve(without[tick]);
    if (a.status != HlspStatus::kOptimal || b.status != HlspStatus::kOptimal ||
        c.status != HlspStatus::kOptimal) {
      break;
    }
    resumed += b.resumed_levels == 2 ? 1 : 0;
    active += a.levels[0].active_rows > 0 ? 1 : 0;
    worst = std::max(worst, (b.x - c.x).lpNorm<Eigen::Infinity>());
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ((test_support::allocation_counts() - before).cpp, 0);
  EXPECT_EQ(resumed, 400);
  EXPECT_GT(active, 50);  // the shared limits are active: the kept working set matters
  EXPECT_LT(worst, 1e-9);
  // After the transition the second solver goes on alone, warm from the shared levels' working
  // sets it was handed: on the next tick its levels take the changes of a solver that solved them
  // itself all along, not those of a cold start.
  HlspSolver cold(capacity);
  HlspProblem next_tick(capacity), unused(capacity);
  pair.fill(400, next_tick, unused);
  const HlspResult& after = second.solve(next_tick);
  const HlspResult& warm = first.solve(next_tick);
  const HlspResult& from_cold = cold.solve(next_tick);
  ASSERT_EQ(after.status, HlspStatus::kOptimal);
  EXPECT_LT((after.x - warm.x).lpNorm<Eigen::Infinity>(), 1e-9);
  const auto shared_changes = [](const HlspResult& r) {
    return r.levels[0].iterations + r.levels[1].iterations;
  };
  EXPECT_EQ(shared_changes(after), shared_changes(warm));
  EXPECT_LT(shared_changes(warm), shared_changes(from_cold));  // else this would show nothing
}

TEST(HlspSolverResumed, FallsBackToAPlainSolveWhenTheStateDoesNotApply) {
  const TransitionPair pair(11u);
  const HlspCapacity& capacity = pair.capacity();
  HlspProblem a(capacity), b(capacity);
  pair.fill(5, a, b);
  HlspSolver first(capacity), second(capacity), alone(capacity);
  const Eigen::VectorXd expected = alone.solve(b).x;

  first.solve(a);  // kept nothing
  EXPECT_EQ(second.solve_resumed(b, first).resumed_levels, 0);
  EXPECT_LT((second.result().x - expected).lpNorm<Eigen::Infinity>(), 1e-9);

  first.solve(a, 2);
  b.level(1).b()(3) += 1e-12;  // a shared level that is not the same any more
  EXPECT_EQ(second.solve_resumed(b, first).resumed_levels, 0);
  EXPECT_EQ(second.result().x, alone.solve(b).x);
  b.level(1).b()(3) -= 1e-12;

  second.settings().feasibility_tolerance = 1e-9;  // the kept levels were solved differently
  EXPECT_EQ(second.solve_resumed(b, first).resumed_levels, 0);
  second.settings() = first.settings();
  EXPECT_EQ(second.solve_resumed(b, first).resumed_levels, 2);
  EXPECT_LT((second.result().x - expected).lpNorm<Eigen::Infinity>(), 1e-9);

  EXPECT_EQ(first.solve_resumed(a, first).resumed_levels, 0);  // its own state: a plain solve

  first.solve(a, 4);  // every level: nothing left to hand over
  EXPECT_EQ(second.solve_resumed(b, first).resumed_levels, 0);

  HlspCapacity other = capacity;
  other.levels[1].max_bounds = 2;  // another row layout
  HlspSolver elsewhere(other);
  first.solve(a, 2);
  EXPECT_EQ(elsewhere.solve_resumed(b, first).resumed_levels, 0);
  EXPECT_LT((elsewhere.result().x - expected).lpNorm<Eigen::Infinity>(), 1e-9);

  // The same number of rows per level, split differently between general and bound rows: the
  // row ids differ, so the kept working set would name other rows.
  HlspCapacity split_a = capacity, split_b = capacity;
  split_a.levels[0] = {0, 7, 14};
  split_b.levels[0] = {0, 8, 13};
  HlspSolver first_split(split_a), second_split(split_b);
  first_split.solve(a, 2);
  EXPECT_EQ(second_split.solve_resumed(b, first_split).resumed_levels, 0);
  EXPECT_LT((second_split.result().x - expected).lpNorm<Eigen::Infinity>(), 1e-9);

  // A refused solve keeps nothing, not even the state of the solve before it.
  first.solve(a, 2);
  first.settings().max_iterations = 0;
  EXPECT_EQ(first.solve(a, 2).status, HlspStatus::kInvalidInput);
  first.settings() = second.settings();
  EXPECT_EQ(second.solve_resumed(b, first).resumed_levels, 0);
}

}  // namespace
}  // namespace ahqp::solver
