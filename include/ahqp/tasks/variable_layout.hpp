// Where each part of the optimisation variable lives: the augmented χ = [q̇; ẋ_d] of the paper's
// (7), or the classical χ = q̇ with the Cartesian reference x_d supplied from outside (Fig. 1a).
#pragma once

#include <string_view>

namespace ahqp::tasks {

enum class Layout {
  kAugmented = 0,  ///< χ = [q̇; ẋ_d] ∈ R^{n+m}: the hierarchy generates x_d online (7)
  kClassical,  ///< χ = q̇ ∈ R^n: x_d and ẋ_d are inputs of each tick (the paper's Fig. 1a)
};

std::string_view to_string(Layout layout);

/// Sizes and offsets of χ. n joints; m = 6 (position over rotation vector, in W) or m = 3
/// (position only). In the classical layout ẋ_d is not a variable (xdot_size() == 0).
struct VariableLayout {
  Layout layout = Layout::kAugmented;
  int n = 0;  ///< number of joints
  int m = 6;  ///< Cartesian task dimension: 6 (pose) or 3 (position)

  bool augmented() const { return layout == Layout::kAugmented; }
  int dq_offset() const { return 0; }
  int xdot_offset() const { return n; }
  int xdot_size() const { return augmented() ? m : 0; }
  int num_variables() const { return n + xdot_size(); }
  /// True when n > 0 and m is 3 or 6.
  bool valid() const { return n > 0 && (m == 3 || m == 6); }
};

}  // namespace ahqp::tasks
