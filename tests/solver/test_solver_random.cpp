// 10 000+ seeded random hierarchies against the enumerating reference of reference_hlsp.hpp.
#include "random_hierarchy.hpp"
#include "reference_hlsp.hpp"

#include <ahqp/solver/hlsp_solver.hpp>

#include <gtest/gtest.h>

namespace ahqp::solver {
namespace {

using testing::DenseHierarchy;
using testing::RandomKind;

TEST(HlspSolverRandom, MatchesEnumeratingReferenceOnTenThousandProblems) {
  constexpr int kProblems = 10200;
  testing::RandomHierarchy generator(20261213u);
  int failures = 0;
  int with_active_rows = 0;
  int with_conflict = 0;
  for (int i = 0; i < kProblems; ++i) {
    const auto kind = static_cast<RandomKind>(i % testing::kNumRandomKinds);
    const bool regularise = (i / testing::kNumRandomKinds) % 2 == 0;
    const DenseHierarchy h = generator.make(kind, 4, regularise);
    const HlspProblem problem = testing::make_problem(h);
    HlspSolver solver(problem.capacity());
    const HlspResult& result = solver.solve(problem);
    const testing::ReferenceSolution reference = testing::reference_solve(h);
    const std::string why = testing::compare_with_reference(h, result, reference, regularise);
    if (!why.empty()) {
      ++failures;
      ADD_FAILURE() << "problem " << i << " (kind " << static_cast<int>(kind) << "): " << why;
      if (failures > 10) break;
    }
    for (const auto& level : result.levels) with_active_rows += level.active_rows > 0 ? 1 : 0;
    for (double v : reference.violation) with_conflict += v > 1e-6 ? 1 : 0;
  }
  EXPECT_EQ(failures, 0);
  // The generator must exercise the interesting cases, not only trivial ones.
  EXPECT_GT(with_active_rows, kProblems / 4);
  EXPECT_GT(with_conflict, kProblems / 4);
}

}  // namespace
}  // namespace ahqp::solver
