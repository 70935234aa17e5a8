// The warm start under stack transitions: consecutive problems that have nothing in common (the
// previous working set is a bad guess), with degenerate data (integer entries, repeated rows,
// equal bounds). A warm-started solve must reach the cold answer; the anti-cycling safeguard
// (a level restarted cold after too many active-set changes) must give it too, without
// allocating.
#include <ahqp/solver/hlsp_solver.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../common/allocation_counter.hpp"

namespace ahqp::solver {
namespace {

constexpr int kN = 8;
constexpr double kInf = std::numeric_limits<double>::infinity();

HlspCapacity transition_capacity() {
  return {kN, {{0, 6, kN}, {4, 6, 0}, {4, 6, 0}, {4, 6, 0}, {kN, 0, 0}}};
}

// A random problem of the capacity above: joint-limit-like bounds, then three levels of
// equalities and two-sided rows with entries in {-1, 0, 1} (many repeated rows and ties), then a
// regularisation level that makes x unique.
void fill_degenerate(std::mt19937& rng, HlspProblem& problem) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal;
  auto entry = [&] { return static_cast<double>(static_cast<int>(uniform(rng) * 3.0) - 1); };
  const double scale = 1.0 + 3.0 * uniform(rng);
  HlspLevel& limits = problem.level(0);
  limits.resize(0, static_cast<int>(uniform(rng) * 7.0), kN);
  for (int i = 0; i < kN; ++i) {
    limits.bound_index()(i) = i;
    limits.bound_coefficient()(i) = 1.0;
    limits.bound_lower()(i) = -0.3 - uniform(rng);
    limits.bound_upper()(i) = 0.3 + uniform(rng);
  }
  for (int k = 0; k < 4; ++k) {
    HlspLevel& lv = problem.level(k);
    const int ne = k == 0 ? 0 : static_cast<int>(uniform(rng) * 5.0);
    const int ni = k == 0 ? lv.num_inequalities() : static_cast<int>(uniform(rng) * 7.0);
    lv.resize(ne, ni, k == 0 ? kN : 0);
    for (int i = 0; i < ne; ++i) {
      for (int j = 0; j < kN; ++j) lv.A()(i, j) = entry();
      lv.b()(i) = std::round(scale * normal(rng));
    }
    for (int i = 0; i < ni; ++i) {
      for (int j = 0; j < kN; ++j) lv.C()(i, j) = entry();
      if (i > 0 && uniform(rng) < 0.3) lv.C().row(i) = lv.C().row(i - 1);
      const double centre = std::round(scale * normal(rng));
      const double half_width = uniform(rng) < 0.3 ? 0.0 : 1.0;
      lv.lower()(i) = centre - half_width;
      lv.upper()(i) = centre + half_width;
      const double one_sided = uniform(rng);
      if (one_sided < 0.2) {
        lv.lower()(i) = -kInf;
      } else if (one_sided < 0.4) {
        lv.upper()(i) = kInf;
      }
    }
  }
  HlspLevel& regularisation = problem.level(4);
  regularisation.resize(kN, 0, 0);
  regularisation.A().setIdentity();
  regularisation.A() *= 0.1;
  regularisation.b().setZero();
}

// Solves `ticks` unrelated problems warm and cold; expects the same x and violations. Returns
// the number of levels the safeguard restarted.
int compare_warm_with_cold(const HlspSettings& warm_settings, unsigned seed, int ticks,
                           bool check_allocations) {
  std::mt19937 rng(seed);
  HlspProblem problem(transition_capacity());
  HlspSolver warm(transition_capacity(), warm_settings);
  HlspSettings cold_settings;
  cold_settings.warm_start = false;
  HlspSolver cold(transition_capacity(), cold_settings);
  int restarts = 0;
  for (int tick = 0; tick < ticks; ++tick) {
    fill_degenerate(rng, problem);
    const auto before = ahqp::test_support::allocation_counts();
    if (check_allocations) Eigen::internal::set_is_malloc_allowed(false);
    const HlspResult& a = warm.solve(problem);
    if (check_allocations) Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ((ahqp::test_support::allocation_counts() - before).cpp, 0) << "tick " << tick;
    const HlspResult& b = cold.solve(problem);
    EXPECT_EQ(a.status, HlspStatus::kOptimal) << "tick " << tick;
    EXPECT_EQ(b.status, HlspStatus::kOptimal) << "tick " << tick;
    const double x_scale = std::max(1.0, b.x.lpNorm<Eigen::Infinity>());
    EXPECT_LE((a.x - b.x).lpNorm<Eigen::Infinity>(), 1e-8 * x_scale) << "tick " << tick;
    for (int k = 0; k < problem.num_levels(); ++k) {
      EXPECT_NEAR(a.levels[k].violation, b.levels[k].violation,
                  1e-8 * (1.0 + b.levels[k].violation))
          << "tick " << tick << " level " << k;
      EXPECT_FALSE(b.levels[k].restarted_cold);  // only warm-started levels restart
      restarts += a.levels[k].restarted_cold ? 1 : 0;
    }
    if (::testing::Test::HasFailure()) break;
  }
  return restarts;
}

TEST(HlspSolverAntiCycling, WarmStartsAcrossUnrelatedTicksReachTheColdAnswer) {
  compare_warm_with_cold(HlspSettings{}, 11u, 4000, false);
}

// With no change allowed per row, every warm-started level that needs more than two changes is
// restarted: the restart path itself must give the cold answer, and never allocate.
TEST(HlspSolverAntiCycling, ARestartedLevelGivesTheColdAnswerWithoutAllocating) {
  HlspSettings settings;
  settings.warm_changes_per_row = 0;
  const int restarts = compare_warm_with_cold(settings, 12u, 2000, true);
  EXPECT_GT(restarts, 100);  // the test really exercises the restart
}

TEST(HlspSolverAntiCycling, ANegativeBudgetIsABadSetting) {
  HlspSettings settings;
  settings.warm_changes_per_row = -1;
  EXPECT_EQ(settings.validate(), HlspError::kBadSettings);
}

}  // namespace
}  // namespace ahqp::solver
