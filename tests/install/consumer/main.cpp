// A program outside the ahqp tree, built against the installed package: it solves a tiny
// two-level hierarchy through ahqp::ahqp and checks the answer it knows in closed form.
#include <ahqp/solver/hlsp_solver.hpp>
#include <ahqp/version.hpp>

#include <cmath>
#include <cstdio>

int main() {
  using namespace ahqp::solver;
  // Level 0: x0 + x1 = 2 (hard); level 1: x0 = 0, x1 = 0. Closed form: x = (1, 1).
  const HlspCapacity capacity{2, {{1, 0, 0}, {2, 0, 0}}};
  HlspProblem problem(capacity);
  problem.level(0).A() << 1, 1;
  problem.level(0).b() << 2;
  problem.level(1).A() << 1, 0, 0, 1;
  problem.level(1).b() << 0, 0;
  HlspSolver solver(capacity);
  const HlspResult& result = solver.solve(problem);
  const bool ok = result.status == HlspStatus::kOptimal && std::abs(result.x(0) - 1.0) < 1e-12 &&
                  std::abs(result.x(1) - 1.0) < 1e-12;
  std::printf("ahqp %s: x = (%g, %g), %s\n", ahqp::kVersionString, result.x(0), result.x(1),
              ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
