// What a solve of the hierarchy found, level by level.
#pragma once

#include <ahqp/solver/hlsp_status.hpp>

#include <Eigen/Core>

#include <vector>

namespace ahqp::solver {

/// Per-level report.
struct LevelReport {
  double violation = 0.0;  ///< ‖r_k(x)‖₂ at the returned x (hlsp-v1 definition)
  int active_rows = 0;     ///< inequality and bound rows of this level at or beyond a bound at x
  int iterations = 0;      ///< active-set changes while this level was being solved
  int rank = 0;            ///< directions of x this level fixed
  bool restarted_cold = false;  ///< the anti-cycling safeguard restarted this warm-started level
  /// The level's warm start updated the hard factorisation kept from the level above instead of
  /// factorising its hard working set again.
  bool kept_factorisation = false;
  /// The level's rows fix every direction, and a certificate kept from an earlier solve (a
  /// proven lower bound on their smallest singular value, still valid for this solve's rows)
  /// showed it instead of a factorisation of them (docs/solver.md, "Certificates across ticks").
  bool rank_certified = false;
};

/// Result of HlspSolver::solve. Sized at setup; a solve never allocates it again.
struct HlspResult {
  HlspStatus status = HlspStatus::kOptimal;
  HlspError error = HlspError::kNone;  ///< why the input was invalid, when status is kInvalidInput
  int invalid_level = -1;              ///< the level that failed validation, or -1
  Eigen::VectorXd x;                   ///< the solution (n); never NaN
  std::vector<LevelReport> levels;     ///< one per level used by the solve
  int num_levels = 0;
  int iterations = 0;  ///< total over the levels this solve worked on
  /// Levels taken from another solver's state by HlspSolver::solve_resumed (their reports are
  /// that solver's; 0 for a solve of its own).
  int resumed_levels = 0;
  double solve_us = 0.0;  ///< wall time of the solve in microseconds
};

}  // namespace ahqp::solver
