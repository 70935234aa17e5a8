// Tunable settings of the hierarchical least-squares solver.
#pragma once

#include <ahqp/solver/hlsp_status.hpp>

namespace ahqp::solver {

/// Plain settings with in-class defaults; may change between solves.
struct HlspSettings {
  /// Largest number of active-set changes over all levels of one solve.
  int max_iterations = 500;
  /// Relative threshold below which a pivot counts as zero in the rank decisions.
  double rank_tolerance = 1e-12;
  /// Tolerance on primal feasibility of inequality rows, relative to the row's scale
  /// ‖row‖·max(1, ‖x‖∞) + |bound|. A row of a solved level whose violation is below it counts as
  /// satisfied (kept as an inequality for the lower levels), above it as violated (fixed).
  double feasibility_tolerance = 1e-10;
  /// A Lagrange multiplier of the wrong sign is taken as zero when its force ‖row‖·|λ| is below
  /// this fraction of the level's current residual forces Σ|r_i|·‖row_i‖.
  double dual_tolerance = 1e-9;
  /// Start from the active set of the previous solve (consecutive control ticks differ little).
  bool warm_start = true;
  /// Anti-cycling: a warm-started level that makes more than this many active-set changes per
  /// inequality row it involves (plus 2) restarts once from its cold starting point.
  int warm_changes_per_row = 2;
  /// Keep the hard working set's factorisation across a level transition that fixes few
  /// directions, and update it to the next level's warm working set (docs/solver.md, "Kept
  /// factorisation"); false refactorises the hard rows at every level (the same solution to
  /// rounding, for comparisons).
  bool keep_factorisation = true;

  HlspError validate() const;
  bool operator==(const HlspSettings&) const = default;
};

}  // namespace ahqp::solver
