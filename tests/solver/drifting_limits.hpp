// The drifting hard level of the Panda-like test stacks (13 variables): joint-like bounds that
// move with t and general rows G x within ±1.5.
#pragma once

#include <ahqp/solver/hlsp_problem.hpp>

#include <cmath>

namespace ahqp::solver::testing {

inline void fill_drifting_limits(double t, int bounds, const Eigen::MatrixXd& G,
                                 HlspLevel& limits) {
  limits.resize(0, static_cast<int>(G.rows()), bounds);
  for (int i = 0; i < bounds; ++i) {
    limits.bound_index()(i) = i;
    limits.bound_coefficient()(i) = 1.0;
    limits.bound_lower()(i) = -0.3 - 0.1 * std::sin(t + i);
    limits.bound_upper()(i) = 0.3 + 0.1 * std::cos(t + i);
  }
  limits.C() = G;
  limits.lower().setConstant(-1.5);
  limits.upper().setConstant(1.5);
}

}  // namespace ahqp::solver::testing
