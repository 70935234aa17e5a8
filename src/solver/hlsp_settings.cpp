#include <ahqp/solver/hlsp_settings.hpp>

#include <cmath>

namespace ahqp::solver {

namespace {
bool is_small_positive(double value) {
  return std::isfinite(value) && value > 0.0 && value < 1.0;
}
}  // namespace

HlspError HlspSettings::validate() const {
  if (max_iterations < 1 || warm_changes_per_row < 0) return HlspError::kBadSettings;
  if (!is_small_positive(rank_tolerance) || !is_small_positive(feasibility_tolerance) ||
      !is_small_positive(dual_tolerance)) {
    return HlspError::kBadSettings;
  }
  return HlspError::kNone;
}

}  // namespace ahqp::solver
