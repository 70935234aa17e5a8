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

  /// Forgets the warm-start information (the next solve starts cold).
  void reset_warm_start();

  HlspSettings& settings() { return settings_; }
  const HlspSettings& settings() const { return settings_; }
  const HlspResult& result() const { return result_; }

 private:
  HlspSettings settings_;
  HlspResult result_;
  std::unique_ptr<HlspWorkspace> workspace_;
};

}  // namespace ahqp::solver
