#include <ahqp/solver/hlsp_problem.hpp>

#include "dense_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ahqp::solver {

namespace {

template <typename Block>
bool all_finite(const Block& block) {
  return detail::largest_exponent(block, 0) < detail::kExponentBits;
}

// A bound pair is valid when neither is NaN, lower is not +inf, upper is not -inf, lower <= upper.
HlspError check_interval(double lower, double upper) {
  if (std::isnan(lower) || std::isnan(upper)) return HlspError::kLowerAboveUpper;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (lower == kInf || upper == -kInf) return HlspError::kNonFinite;
  if (lower > upper) return HlspError::kLowerAboveUpper;
  return HlspError::kNone;
}

}  // namespace

HlspLevel::HlspLevel(int num_variables, const LevelCapacity& capacity, std::string name)
    : capacity_(capacity),
      name_(std::move(name)),
      A_(Eigen::MatrixXd::Zero(capacity.max_equalities, num_variables)),
      b_(Eigen::VectorXd::Zero(capacity.max_equalities)),
      C_(Eigen::MatrixXd::Zero(capacity.max_inequalities, num_variables)),
      lower_(Eigen::VectorXd::Constant(capacity.max_inequalities,
                                       -std::numeric_limits<double>::infinity())),
      upper_(Eigen::VectorXd::Constant(capacity.max_inequalities,
                                       std::numeric_limits<double>::infinity())),
      bound_index_(Eigen::VectorXi::Zero(capacity.max_bounds)),
      bound_coefficient_(Eigen::VectorXd::Ones(capacity.max_bounds)),
      bound_lower_(
          Eigen::VectorXd::Constant(capacity.max_bounds, -std::numeric_limits<double>::infinity())),
      bound_upper_(
          Eigen::VectorXd::Constant(capacity.max_bounds, std::numeric_limits<double>::infinity())) {
  num_equalities_ = capacity.max_equalities;
  num_inequalities_ = capacity.max_inequalities;
  num_bounds_ = capacity.max_bounds;
}

HlspError HlspLevel::resize(int num_equalities, int num_inequalities, int num_bounds) {
  if (num_equalities < 0 || num_inequalities < 0 || num_bounds < 0 ||
      num_equalities > capacity_.max_equalities || num_inequalities > capacity_.max_inequalities ||
      num_bounds > capacity_.max_bounds) {
    return HlspError::kCapacityExceeded;
  }
  num_equalities_ = num_equalities;
  num_inequalities_ = num_inequalities;
  num_bounds_ = num_bounds;
  return HlspError::kNone;
}

HlspError HlspLevel::copy_rows(const HlspLevel& other) {
  if (other.A_.cols() != A_.cols()) return HlspError::kSizeMismatch;
  const HlspError error =
      resize(other.num_equalities(), other.num_inequalities(), other.num_bounds());
  if (error != HlspError::kNone) return error;
  A() = other.A();
  b() = other.b();
  C() = other.C();
  lower() = other.lower();
  upper() = other.upper();
  bound_index() = other.bound_index();
  bound_coefficient() = other.bound_coefficient();
  bound_lower() = other.bound_lower();
  bound_upper() = other.bound_upper();
  damping = other.damping;
  return HlspError::kNone;
}

HlspProblem::HlspProblem(const HlspCapacity& capacity)
    : capacity_(capacity),
      num_variables_(capacity.num_variables),
      num_levels_(static_cast<int>(capacity.levels.size())) {
  levels_.reserve(capacity.levels.size());
  for (const LevelCapacity& level : capacity.levels) levels_.emplace_back(num_variables_, level);
}

HlspError HlspProblem::set_num_levels(int num_levels) {
  if (num_levels < 0 || num_levels > max_levels()) return HlspError::kCapacityExceeded;
  num_levels_ = num_levels;
  return HlspError::kNone;
}

HlspError HlspProblem::validate(int* invalid_level) const {
  if (invalid_level != nullptr) *invalid_level = -1;
  if (num_variables_ < 1) return HlspError::kSizeMismatch;
  for (int k = 0; k < num_levels_; ++k) {
    const HlspError error = validate_level(k);
    if (error != HlspError::kNone) {
      if (invalid_level != nullptr) *invalid_level = k;
      return error;
    }
  }
  return HlspError::kNone;
}

HlspError HlspProblem::validate_level(int k) const {
  const HlspLevel& lv = level(k);
  if (lv.A().cols() != num_variables_ || lv.C().cols() != num_variables_) {
    return HlspError::kSizeMismatch;
  }
  if (!all_finite(lv.A()) || !all_finite(lv.b()) || !all_finite(lv.C()) ||
      !all_finite(lv.bound_coefficient()) || !std::isfinite(lv.damping) || lv.damping < 0.0) {
    return HlspError::kNonFinite;
  }
  for (int i = 0; i < lv.num_inequalities(); ++i) {
    const HlspError error = check_interval(lv.lower()(i), lv.upper()(i));
    if (error != HlspError::kNone) return error;
  }
  for (int i = 0; i < lv.num_bounds(); ++i) {
    const int index = lv.bound_index()(i);
    if (index < 0 || index >= num_variables_) return HlspError::kBadIndex;
    if (lv.bound_coefficient()(i) == 0.0) return HlspError::kBadIndex;  // as documented
    const HlspError error = check_interval(lv.bound_lower()(i), lv.bound_upper()(i));
    if (error != HlspError::kNone) return error;
  }
  return HlspError::kNone;
}

}  // namespace ahqp::solver
