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
  /// Tolerance on primal feasibility of inequality rows (relative to the row's scale).
  double feasibility_tolerance = 1e-12;
  /// Start from the active set of the previous solve (consecutive control ticks differ little).
  bool warm_start = true;

  HlspError validate() const;
};

}  // namespace ahqp::solver
