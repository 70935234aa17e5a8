// A hierarchical least-squares problem (hlsp-v1 semantics, see docs/solver.md), sized once.
#pragma once

#include <ahqp/solver/hlsp_status.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace ahqp::solver {

/// Largest number of rows one level may ever hold. Fixed at setup.
struct LevelCapacity {
  int max_equalities = 0;    ///< rows of A x = b
  int max_inequalities = 0;  ///< general rows of lower <= C x <= upper
  int max_bounds = 0;        ///< rows lower <= coefficient * x[index] <= upper
};

/// The structural sizes of a problem: the only thing that allocates is building from this.
struct HlspCapacity {
  int num_variables = 0;
  std::vector<LevelCapacity> levels;
};

/// One priority level. The buffers are sized at capacity; resize() selects how many rows this
/// tick uses (no allocation). Infinite bounds (±std::numeric_limits<double>::infinity()) mean
/// "absent". Each accessor returns a block of exactly the used rows.
class HlspLevel {
 public:
  HlspLevel(int num_variables, const LevelCapacity& capacity, std::string name = {});

  /// Selects the row counts for this tick. Returns kCapacityExceeded (and changes nothing) when a
  /// count is negative or above the capacity. Never allocates.
  HlspError resize(int num_equalities, int num_inequalities, int num_bounds);

  /// Makes this level's used rows and damping those of `other` (whose row counts must fit this
  /// level's capacity, else kCapacityExceeded and nothing changes). Never allocates.
  HlspError copy_rows(const HlspLevel& other);

  int num_equalities() const { return num_equalities_; }
  int num_inequalities() const { return num_inequalities_; }
  int num_bounds() const { return num_bounds_; }
  const LevelCapacity& capacity() const { return capacity_; }
  const std::string& name() const { return name_; }
  void set_name(std::string name) { name_ = std::move(name); }

  // Equality rows A x = b (num_equalities × n, num_equalities).
  auto A() { return A_.topRows(num_equalities_); }
  auto A() const { return A_.topRows(num_equalities_); }
  auto b() { return b_.head(num_equalities_); }
  auto b() const { return b_.head(num_equalities_); }

  // General inequality rows lower <= C x <= upper (num_inequalities × n).
  auto C() { return C_.topRows(num_inequalities_); }
  auto C() const { return C_.topRows(num_inequalities_); }
  auto lower() { return lower_.head(num_inequalities_); }
  auto lower() const { return lower_.head(num_inequalities_); }
  auto upper() { return upper_.head(num_inequalities_); }
  auto upper() const { return upper_.head(num_inequalities_); }

  // Simple bound rows bound_lower <= bound_coefficient * x[bound_index] <= bound_upper. They mean
  // exactly the same as a C row with one non-zero entry, and are handled without dense algebra.
  auto bound_index() { return bound_index_.head(num_bounds_); }
  auto bound_index() const { return bound_index_.head(num_bounds_); }
  auto bound_coefficient() { return bound_coefficient_.head(num_bounds_); }
  auto bound_coefficient() const { return bound_coefficient_.head(num_bounds_); }
  auto bound_lower() { return bound_lower_.head(num_bounds_); }
  auto bound_lower() const { return bound_lower_.head(num_bounds_); }
  auto bound_upper() { return bound_upper_.head(num_bounds_); }
  auto bound_upper() const { return bound_upper_.head(num_bounds_); }

  /// Damping ρ >= 0 of (11): this level minimises ‖r_k‖² + ρ²‖x − x_prev_levels‖² restricted to
  /// the freedom left by the higher levels. 0 (the default) is the exact hierarchy.
  double damping = 0.0;

 private:
  LevelCapacity capacity_;
  std::string name_;
  int num_equalities_ = 0;
  int num_inequalities_ = 0;
  int num_bounds_ = 0;
  // Column-major, so that blocks of them bind to Eigen::Ref<Eigen::MatrixXd> (tasks write rows
  // into such blocks).
  Eigen::MatrixXd A_;
  Eigen::VectorXd b_;
  Eigen::MatrixXd C_;
  Eigen::VectorXd lower_, upper_;
  Eigen::VectorXi bound_index_;
  Eigen::VectorXd bound_coefficient_, bound_lower_, bound_upper_;
};

/// Levels 0 … num_levels()-1 in decreasing priority over n variables.
class HlspProblem {
 public:
  explicit HlspProblem(const HlspCapacity& capacity);

  int num_variables() const { return num_variables_; }
  /// Levels used this tick; starts at the capacity's level count.
  int num_levels() const { return num_levels_; }
  /// Uses only the first `num_levels` levels this tick (no allocation).
  HlspError set_num_levels(int num_levels);
  int max_levels() const { return static_cast<int>(levels_.size()); }

  HlspLevel& level(int k) { return levels_[static_cast<std::size_t>(k)]; }
  const HlspLevel& level(int k) const { return levels_[static_cast<std::size_t>(k)]; }

  /// Checks sizes, finiteness, lower <= upper and bound indices of the used levels. On error,
  /// `*invalid_level` (when given) names the first bad level. Never allocates.
  HlspError validate(int* invalid_level = nullptr) const;
  /// The same checks for level k alone.
  HlspError validate_level(int k) const;

  const HlspCapacity& capacity() const { return capacity_; }

 private:
  HlspCapacity capacity_;
  int num_variables_ = 0;
  int num_levels_ = 0;
  std::vector<HlspLevel> levels_;
};

}  // namespace ahqp::solver
