// Comparison of a solution with a file's reference, with the tolerance rule of
// ../shared/tools/check-hlsp (so that `ahqp hlsp bench` counts failures the way the check does).
#pragma once

#include <ahqp/io/hlsp_json.hpp>

#include <Eigen/Core>

#include <vector>

namespace ahqp::io {

struct HlspComparison {
  bool violations_match = true;  ///< every level within tolerance of the reference violation
  bool x_matches = true;         ///< x within tol·max(1, |x_ref|∞) (checked only when unique)
  double max_abs_x_error = 0.0;  ///< |x − x_ref|∞ (0 when the reference has no x)
  int worst_level = -1;          ///< the level (in the file's order) that failed, or -1
};

/// The violation ‖r_k(x)‖₂ of `problem`'s level k, computed directly from the rows.
double level_violation(const solver::HlspProblem& problem, int k, const Eigen::VectorXd& x);

/// check-hlsp's scale of level k: the largest ‖row‖·max(1, |x_ref|∞) + |rhs| over the equality rows
/// and the inequality rows active (within 1e-7) or violated at x_ref.
double level_scale(const solver::HlspProblem& problem, int k, const Eigen::VectorXd& x_ref);

/// Compares x with the reference. `level_of[j]` maps the file's level j to the problem's level.
HlspComparison compare_with_reference(const solver::HlspProblem& problem,
                                      const std::vector<int>& level_of, const Eigen::VectorXd& x,
                                      const HlspReference& reference, double tolerance = 1e-6);

}  // namespace ahqp::io
