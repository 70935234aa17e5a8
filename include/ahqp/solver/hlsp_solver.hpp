// The hierarchical least-squares solver: strict priorities, equalities and inequalities at every
// level, warm-started from the previous solve. See docs/solver.md for the algorithm.
#pragma once

#include <ahqp/solver/hlsp_problem.hpp>
#include <ahqp/solver/hlsp_result.hpp>
#include <ahqp/solver/hlsp_settings.hpp>

#include <memory>

namespace ahqp::solver {

class HlspWorkspace;  // private: every buffer a solve needs, allocated once

class HlspSolver {
 public:
  /// Allocates the workspace for problems of up to `capacity` (the only allocating call).
  explicit HlspSolver(const HlspCapacity& capacity, const HlspSettings& settings = {});
  ~HlspSolver();
  HlspSolver(HlspSolver&&) noexcept;
  HlspSolver& operator=(HlspSolver&&) noexcept;

  /// Solves `problem` (built from the same or a smaller capacity). Never allocates, throws or
  /// prints. Invalid input gives status kInvalidInput with the error and level named.
  const HlspResult& solve(const HlspProblem& problem);

  /// As solve(problem), and keeps the state the solve reached after its first `keep_levels`
  /// levels (when it reaches them and more levels follow), so that another solver can continue
  /// from there with solve_resumed().
  const HlspResult& solve(const HlspProblem& problem, int keep_levels);

  /// Solves `problem` whose first levels are the ones `source` kept the state of (its last solve,
  /// with keep_levels): those levels are not solved again, the solve continues from `source`'s
  /// state after them. This gives the optimum of the same hierarchy at the cost of the remaining
  /// levels only; a stack transition, whose two problems differ only below the changed level,
  /// is the use. Those levels are compared number for number with the problem `source` solved.
  /// That problem object must still exist, unchanged since that solve: the comparison reads it,
  /// and if it was edited since, it would compare against the edit, not against what the kept
  /// state came from. When the levels differ, when `source` kept nothing (or its last solve was
  /// refused), or when the two solvers' settings or their capacities' inequality or bound rows
  /// differ, this is a plain solve(problem). result().resumed_levels says which happened. Never
  /// allocates, throws or prints.
  const HlspResult& solve_resumed(const HlspProblem& problem, const HlspSolver& source);

  /// Forgets the warm-start information (the next solve starts cold).
  void reset_warm_start();

  HlspSettings& settings() { return settings_; }
  const HlspSettings& settings() const { return settings_; }
  const HlspResult& result() const { return result_; }

 private:
  const HlspResult& run(const HlspProblem& problem, int keep_levels, const HlspSolver* source);

  HlspSettings settings_;
  HlspResult result_;
  std::unique_ptr<HlspWorkspace> workspace_;
};

}  // namespace ahqp::solver
