// Bad input gives kInvalidInput with the error and level named, never a crash or a solve.
#include <ahqp/solver/hlsp_solver.hpp>

#include <gtest/gtest.h>

#include <limits>

namespace ahqp::solver {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

HlspCapacity small_capacity() {
  return {3, {{1, 1, 1}, {2, 1, 0}}};
}

HlspProblem valid_problem() {
  HlspProblem problem(small_capacity());
  HlspLevel& a = problem.level(0);
  a.A() << 1, 0, 0;
  a.b() << 1;
  a.C() << 0, 1, 1;
  a.lower() << -1;
  a.upper() << 1;
  a.bound_index() << 2;
  a.bound_coefficient() << 1;
  a.bound_lower() << -kInf;
  a.bound_upper() << 0.5;
  HlspLevel& b = problem.level(1);
  b.A() << 1, 1, 1, 0, 1, 0;
  b.b() << 3, 1;
  b.C() << 1, -1, 0;
  b.lower() << -kInf;
  b.upper() << kInf;
  return problem;
}

void expect_invalid(const HlspProblem& problem, HlspError error, int level) {
  HlspSolver solver(small_capacity());
  const HlspResult& result = solver.solve(problem);
  EXPECT_EQ(result.status, HlspStatus::kInvalidInput);
  EXPECT_EQ(result.error, error) << to_string(result.error);
  EXPECT_EQ(result.invalid_level, level);
}

TEST(HlspSolverInvalidInput, TheValidProblemSolves) {
  HlspSolver solver(small_capacity());
  EXPECT_EQ(solver.solve(valid_problem()).status, HlspStatus::kOptimal);
}

TEST(HlspSolverInvalidInput, NonFiniteEntriesAreNamed) {
  HlspProblem p = valid_problem();
  p.level(1).A()(1, 2) = kNaN;
  expect_invalid(p, HlspError::kNonFinite, 1);
  p = valid_problem();
  p.level(0).b()(0) = kInf;
  expect_invalid(p, HlspError::kNonFinite, 0);
  p = valid_problem();
  p.level(1).damping = kNaN;
  expect_invalid(p, HlspError::kNonFinite, 1);
}

// Every entry of every matrix, right-hand side and bound coefficient, with each non-finite value
// (and huge or tiny finite values, which must pass).
TEST(HlspSolverInvalidInput, EveryNonFiniteEntryIsFoundAndFiniteExtremesPass) {
  const double kBad[] = {kNaN, kInf, -kInf};
  const double kFine[] = {std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                          std::numeric_limits<double>::denorm_min(), -1e-300};
  for (int k = 0; k < 2; ++k) {
    for (int which = 0; which < 4; ++which) {
      HlspProblem base = valid_problem();
      HlspLevel& lv = base.level(k);
      const int rows = which == 0   ? static_cast<int>(lv.A().size())
                       : which == 1 ? static_cast<int>(lv.b().size())
                       : which == 2 ? static_cast<int>(lv.C().size())
                                    : static_cast<int>(lv.bound_coefficient().size());
      for (int e = 0; e < rows; ++e) {
        auto entry = [&](HlspProblem& p) -> double& {
          HlspLevel& l = p.level(k);
          if (which == 0) return l.A()(e % l.A().rows(), e / l.A().rows());
          if (which == 1) return l.b()(e);
          if (which == 2) return l.C()(e % l.C().rows(), e / l.C().rows());
          return l.bound_coefficient()(e);
        };
        for (double bad : kBad) {
          HlspProblem p = valid_problem();
          entry(p) = bad;
          SCOPED_TRACE(testing::Message() << "level " << k << " array " << which << " entry " << e
                                          << " value " << bad);
          expect_invalid(p, HlspError::kNonFinite, k);
        }
        for (double fine : kFine) {
          HlspProblem p = valid_problem();
          entry(p) = fine;
          EXPECT_EQ(p.validate(), HlspError::kNone) << "level " << k << " array " << which;
        }
      }
    }
  }
}

TEST(HlspSolverInvalidInput, CrossedOrNaNBoundsAreNamed) {
  HlspProblem p = valid_problem();
  p.level(0).lower()(0) = 2.0;
  expect_invalid(p, HlspError::kLowerAboveUpper, 0);
  p = valid_problem();
  p.level(0).bound_upper()(0) = kNaN;
  expect_invalid(p, HlspError::kLowerAboveUpper, 0);
}

TEST(HlspSolverInvalidInput, BadBoundIndexIsNamed) {
  HlspProblem p = valid_problem();
  p.level(0).bound_index()(0) = 3;
  expect_invalid(p, HlspError::kBadIndex, 0);
  p = valid_problem();
  p.level(0).bound_coefficient()(0) = -0.0;  // docs/solver.md: a bound with coefficient 0
  expect_invalid(p, HlspError::kBadIndex, 0);
}

TEST(HlspSolverInvalidInput, ProblemsLargerThanTheSolverAreRefused) {
  HlspProblem wider({4, {{1, 1, 1}, {2, 1, 0}}});
  expect_invalid(wider, HlspError::kSizeMismatch, -1);
  HlspProblem deeper({3, {{1, 1, 1}, {2, 1, 0}, {1, 0, 0}}});
  expect_invalid(deeper, HlspError::kCapacityExceeded, -1);
  HlspProblem p = valid_problem();
  EXPECT_EQ(p.level(0).resize(2, 0, 0), HlspError::kCapacityExceeded);
  EXPECT_EQ(p.level(0).num_equalities(), 1);  // unchanged
}

TEST(HlspSolverInvalidInput, CopyingRowsChecksTheCapacityAndCopiesEveryField) {
  HlspProblem source = valid_problem();
  HlspLevel& a = source.level(0);
  // Values unlike a fresh level's defaults (coefficient 1, bounds ±inf, damping 0).
  a.bound_coefficient() << 2.0;
  a.bound_lower() << -0.25;
  a.damping = 0.3;
  HlspProblem copy(small_capacity());
  HlspLevel& c = copy.level(0);
  c.resize(0, 0, 0);
  EXPECT_EQ(c.copy_rows(a), HlspError::kNone);
  EXPECT_EQ(c.num_equalities(), 1);
  EXPECT_EQ(c.num_inequalities(), 1);
  EXPECT_EQ(c.num_bounds(), 1);
  EXPECT_EQ(c.A(), a.A());
  EXPECT_EQ(c.b(), a.b());
  EXPECT_EQ(c.C(), a.C());
  EXPECT_EQ(c.lower(), a.lower());
  EXPECT_EQ(c.upper(), a.upper());
  EXPECT_EQ(c.bound_index(), a.bound_index());
  EXPECT_EQ(c.bound_coefficient(), a.bound_coefficient());
  EXPECT_EQ(c.bound_lower(), a.bound_lower());
  EXPECT_EQ(c.bound_upper(), a.bound_upper());
  EXPECT_EQ(c.damping, 0.3);
  // Level 1's capacity (2, 1, 0) has no room for level 0's bound row: nothing changes.
  HlspLevel& full = copy.level(1);
  full.A() << 1, 2, 3, 4, 5, 6;
  full.b() << 7, 8;
  full.C() << 9, 10, 11;
  full.lower() << -1;
  full.upper() << 1;
  full.damping = 0.5;
  const HlspLevel before = full;
  EXPECT_EQ(full.copy_rows(a), HlspError::kCapacityExceeded);
  EXPECT_EQ(full.num_equalities(), 2);
  EXPECT_EQ(full.num_inequalities(), 1);
  EXPECT_EQ(full.num_bounds(), 0);
  EXPECT_EQ(full.A(), before.A());
  EXPECT_EQ(full.b(), before.b());
  EXPECT_EQ(full.C(), before.C());
  EXPECT_EQ(full.lower(), before.lower());
  EXPECT_EQ(full.upper(), before.upper());
  EXPECT_EQ(full.damping, 0.5);
  HlspProblem wider({4, {{1, 1, 1}}});
  EXPECT_EQ(wider.level(0).copy_rows(a), HlspError::kSizeMismatch);
}

TEST(HlspSolverInvalidInput, BadSettingsAreRefused) {
  HlspSettings settings;
  settings.rank_tolerance = -1.0;
  EXPECT_EQ(settings.validate(), HlspError::kBadSettings);
  HlspSolver solver(small_capacity(), settings);
  const HlspResult& result = solver.solve(valid_problem());
  EXPECT_EQ(result.status, HlspStatus::kInvalidInput);
  EXPECT_EQ(result.error, HlspError::kBadSettings);
}

}  // namespace
}  // namespace ahqp::solver
