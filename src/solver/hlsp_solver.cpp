// Hierarchical active-set solver with a nullspace basis shared across levels (docs/solver.md).
#include <ahqp/solver/hlsp_solver.hpp>

#include "dense_kernels.hpp"
#include "hlsp_workspace.hpp"
#include "householder_qr.hpp"

#include <Eigen/Householder>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ahqp::solver {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Multiplier noise floor, relative to the largest gradient the level's data can produce.
constexpr double kRoundingMultiplier = 1e-14;
// Rounds of "add the violated hard rows and jump again" a warm start may take.
constexpr int kWarmRepairs = 8;
// Least-squares triangles with a larger diagonal ratio get one step of iterative refinement.
constexpr double kRefineCondition = 1e4;

int total_rows(const LevelCapacity& c) {
  return c.max_inequalities + c.max_bounds;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Setup: the only place that allocates.

HlspWorkspace::HlspWorkspace(const HlspCapacity& capacity)
    : num_variables_(capacity.num_variables),
      max_levels_(static_cast<int>(capacity.levels.size())),
      capacity_(capacity.levels) {
  const int n = num_variables_;
  level_offset_.assign(static_cast<std::size_t>(max_levels_) + 1, 0);
  int largest_level = 0;
  int largest_ls = 0;
  int largest_eq = 0;
  for (int k = 0; k < max_levels_; ++k) {
    const LevelCapacity& c = capacity.levels[static_cast<std::size_t>(k)];
    level_offset_[k + 1] = level_offset_[k] + total_rows(c);
    largest_level = std::max(largest_level, c.max_equalities + total_rows(c));
    largest_ls = std::max(largest_ls, c.max_equalities + total_rows(c) + n);
    largest_eq = std::max(largest_eq, c.max_equalities);
  }
  total_rows_ = level_offset_[max_levels_];
  const auto rows = static_cast<std::size_t>(total_rows_);
  row_level_.assign(rows, 0);
  row_local_.assign(rows, 0);
  row_is_bound_.assign(rows, 0);
  for (int k = 0; k < max_levels_; ++k) {
    const LevelCapacity& c = capacity.levels[static_cast<std::size_t>(k)];
    for (int i = 0; i < total_rows(c); ++i) {
      const int id = level_offset_[k] + i;
      row_level_[id] = k;
      row_is_bound_[id] = i >= c.max_inequalities ? 1 : 0;
      row_local_[id] = i >= c.max_inequalities ? i - c.max_inequalities : i;
    }
  }
  row_used_.assign(rows, 0);
  row_fixed_.assign(rows, 0);
  row_equal_.assign(rows, 0);
  row_lower_.setZero(total_rows_);
  row_upper_.setZero(total_rows_);
  row_norm_.setOnes(total_rows_);
  row_bound_scale_.setZero(total_rows_);
  row_index_.assign(rows, -1);
  row_coefficient_.setOnes(total_rows_);
  dense_rows_.setZero(n, total_rows_);
  side_.assign(rows, 0);
  warm_side_.assign(rows * static_cast<std::size_t>(std::max(max_levels_, 1)), 0);
  warm_valid_.assign(static_cast<std::size_t>(std::max(max_levels_, 1)), 0);
  hard_ids_.assign(rows + 1, 0);
  soft_ids_.assign(rows + 1, 0);
  active_hard_.assign(rows + 1, 0);
  saved_ids_.assign(rows + 1, 0);
  saved_sides_.assign(rows + 1, 0);
  kept_ids_.assign(rows + 1, 0);
  kept_sides_.assign(rows + 1, 0);
  fixed_ids_.assign(static_cast<std::size_t>(largest_level) + 1, 0);

  for (Eigen::VectorXd* v : {&x_, &x_start_, &x_trial_, &p_, &p0_, &xp_, &g_, &gz_, &y_, &z_, &dz_})
    v->setZero(n);
  eq_norm_.setZero(largest_eq);
  eq_index_.assign(static_cast<std::size_t>(largest_eq) + 1, -1);
  eq_residual_.setZero(largest_eq);
  rhs_.setZero(largest_ls);
  res_.setZero(largest_ls);
  work_.setZero(3 * (largest_ls + largest_level + n) + 1);
  basis_.setIdentity(n, n);
  hard_qr_.setZero(n, n);
  hard_tau_.setZero(n);
  rotated_.setZero(n, n);
  ls_.setZero(largest_ls, n);
  ls_copy_.setZero(largest_ls, n);
  ls_tau_.setZero(n);
  ls_weight_.setOnes(n);
  ls_perm_.assign(static_cast<std::size_t>(n) + 1, 0);
  fix_qr_.setZero(n, largest_level);
  fix_tau_.setZero(std::max(largest_level, 1));
  fix_weight_.setOnes(std::max(largest_level, 1));
  fix_perm_.assign(static_cast<std::size_t>(largest_level) + 1, 0);

  snapshot_x_.setZero(n);
  snapshot_basis_.setIdentity(n, n);
  snapshot_side_.assign(rows, 0);
  snapshot_active_hard_.assign(rows + 1, 0);
  snapshot_hard_ids_.assign(rows + 1, 0);
  snapshot_reports_.resize(static_cast<std::size_t>(std::max(max_levels_, 1)));
}

void HlspWorkspace::reset_warm_start() {
  std::fill(warm_valid_.begin(), warm_valid_.end(), 0);
}

bool HlspWorkspace::fits(const HlspProblem& problem) const {
  if (problem.num_variables() != num_variables_ || problem.num_levels() > max_levels_) return false;
  for (int k = 0; k < problem.num_levels(); ++k) {
    const HlspLevel& lv = problem.level(k);
    const LevelCapacity& c = capacity_[static_cast<std::size_t>(k)];
    if (lv.num_equalities() > c.max_equalities || lv.num_inequalities() > c.max_inequalities ||
        lv.num_bounds() > c.max_bounds) {
      return false;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Row access. A row id is a general row of C or a bound row of its level.

double HlspWorkspace::row_dot(int id, const Eigen::VectorXd& v) const {
  const int index = row_index_[id];
  if (index >= 0) return row_coefficient_(id) * v(index);
  return detail::dot(dense_rows_.col(id).data(), v.data(), num_variables_);
}

void HlspWorkspace::row_project(int id, const Eigen::MatrixXd& basis, int first_column, int columns,
                                double* out, int out_stride) const {
  const long ldb = basis.outerStride();
  const double* b = basis.data() + first_column * ldb;
  const int index = row_index_[id];
  if (index >= 0) {
    const double a = row_coefficient_(id);
    for (int j = 0; j < columns; ++j) out[j * out_stride] = a * b[j * ldb + index];
  } else {
    detail::project_row(dense_rows_.col(id).data(), num_variables_, b, ldb, columns, out,
                        out_stride);
  }
}

void HlspWorkspace::row_axpy(int id, double scale, Eigen::VectorXd& v) const {
  const int index = row_index_[id];
  if (index >= 0) {
    v(index) += scale * row_coefficient_(id);
  } else {
    const double* row = dense_rows_.col(id).data();
    for (int l = 0; l < num_variables_; ++l) v(l) += scale * row[l];
  }
}

double HlspWorkspace::interval_scale(double lower, double upper) {
  double bound = 0.0;
  if (std::isfinite(lower)) bound = std::abs(lower);
  if (std::isfinite(upper)) bound = std::max(bound, std::abs(upper));
  return bound;
}

// ---------------------------------------------------------------------------------------------
// The solve: level by level; each level is a convex QP over the set its predecessors left.

HlspError HlspWorkspace::solve(const HlspProblem& problem, const HlspSettings& settings,
                               HlspResult& result, int keep_levels, const HlspWorkspace* source) {
  problem_ = &problem;
  settings_ = &settings;
  const int n = num_variables_;
  const int num_levels = problem.num_levels();

  // One pass over the input copies the rows and screens them for what validate() refuses: the
  // largest exponent field of every number read (all ones is NaN or ±Inf; an integer maximum,
  // which vectorises) and one comparison chain per interval (false for a NaN bound). Only a
  // problem that fails the screen goes through HlspProblem::validate(), which names the error.
  std::uint64_t exponent = 0;
  auto screen = [&](const double* data, long count) {
    exponent = detail::largest_exponent(data, count, exponent);
  };
  // What check_interval() accepts (false for a NaN bound).
  auto valid_interval = [](double lo, double up) { return lo <= up && lo < kInf && up > -kInf; };
  bool suspect = n < 1;
  std::fill(row_used_.begin(), row_used_.end(), 0);
  std::fill(row_equal_.begin(), row_equal_.end(), 0);
  for (int k = 0; k < num_levels; ++k) {
    const HlspLevel& lv = problem.level(k);
    const LevelCapacity& c = capacity_[static_cast<std::size_t>(k)];
    suspect = suspect || !(lv.damping >= 0.0 && lv.damping < kInf) || lv.A().cols() != n ||
              lv.C().cols() != n;
    exponent = detail::largest_exponent(lv.A(), exponent);
    screen(lv.b().data(), lv.num_equalities());
    // Local pointers: a store through (unsigned) char may alias every member and every level
    // field, which would otherwise be reloaded after each one.
    unsigned char* used = row_used_.data();
    unsigned char* equal = row_equal_.data();
    int* index_of = row_index_.data();
    double* row_lo = row_lower_.data();
    double* row_up = row_upper_.data();
    double* norm = row_norm_.data();
    double* bound_scale = row_bound_scale_.data();
    bool bad_interval = false;
    {
      const int ni = lv.num_inequalities();
      const double* C = lv.C().data();
      const long stride = lv.C().outerStride();
      const double* lower = lv.lower().data();
      const double* upper = lv.upper().data();
      double* rows = dense_rows_.data();
      const long ld = dense_rows_.outerStride();
      for (int i = 0; i < ni; ++i) {
        const int id = level_offset_[k] + i;
        const double lo = lower[i];
        const double up = upper[i];
        bad_interval = bad_interval || !valid_interval(lo, up);
        used[id] = 1;
        row_lo[id] = lo;
        row_up[id] = up;
        equal[id] = lo == up ? 1 : 0;
        index_of[id] = -1;
        // A contiguous copy: rows of the column-major C are strided.
        double* row = rows + id * ld;
        for (int l = 0; l < n; ++l) row[l] = C[i + l * stride];
        screen(row, n);
        norm[id] =
            std::max(std::sqrt(detail::dot(row, row, n)), std::numeric_limits<double>::min());
        bound_scale[id] = interval_scale(lo, up);
      }
    }
    {
      const int nb = lv.num_bounds();
      const int first = level_offset_[k] + c.max_inequalities;
      const double* coefficient = lv.bound_coefficient().data();
      const int* index = lv.bound_index().data();
      const double* lower = lv.bound_lower().data();
      const double* upper = lv.bound_upper().data();
      double* row_coefficient = row_coefficient_.data();
      for (int i = 0; i < nb; ++i) {
        const int id = first + i;
        const double a = coefficient[i];
        const double lo = lower[i];
        const double up = upper[i];
        bad_interval =
            bad_interval || !valid_interval(lo, up) || index[i] < 0 || index[i] >= n || a == 0.0;
        used[id] = 1;
        row_lo[id] = lo;
        row_up[id] = up;
        equal[id] = lo == up ? 1 : 0;
        index_of[id] = index[i];
        row_coefficient[id] = a;
        norm[id] = std::abs(a);
        bound_scale[id] = interval_scale(lo, up);
      }
    }
    screen(lv.bound_coefficient().data(), lv.num_bounds());
    suspect = suspect || bad_interval;
  }
  if (suspect || exponent == detail::kExponentBits) {
    const HlspError error = problem.validate(&result.invalid_level);
    if (error != HlspError::kNone) return error;
  }
  std::fill(row_fixed_.begin(), row_fixed_.end(), 0);
  std::fill(side_.begin(), side_.end(), 0);

  x_.setZero();
  basis_.setIdentity();
  free_ = n;
  num_active_hard_ = 0;
  num_hard_ = 0;
  iterations_left_ = settings.max_iterations;
  result.status = HlspStatus::kOptimal;
  result.num_levels = num_levels;
  result.iterations = 0;
  result.resumed_levels = 0;

  int solved = 0;
  if (source != nullptr && can_resume_from(*source, problem)) {
    resume_from(*source, result);
    solved = source->snapshot_levels_;
  }
  for (int k = solved; k < num_levels; ++k) {
    LevelReport& report = result.levels[static_cast<std::size_t>(k)];
    const int before = iterations_left_;
    restarted_cold_ = false;
    const bool complete = solve_level(k);
    report.restarted_cold = restarted_cold_;
    report.iterations = before - iterations_left_;
    result.iterations += report.iterations;
    if (!x_.allFinite()) x_ = x_start_;  // defensive: never hand out NaN
    if (!complete) {
      result.status = HlspStatus::kIterationLimit;
      break;
    }
    finish_level(k, report);
    solved = k + 1;
    if (solved == keep_levels && solved < num_levels) take_snapshot(solved, result);
  }
  const double x_scale = std::max(1.0, x_.lpNorm<Eigen::Infinity>());
  for (int k = 0; k < num_levels; ++k) {
    LevelReport& report = result.levels[static_cast<std::size_t>(k)];
    report_rows(k, x_scale, report);
    if (k >= solved) {
      report.rank = 0;
      if (k > solved) {
        report.iterations = 0;
        report.restarted_cold = false;
      }
    }
  }
  result.x = x_;
  return HlspError::kNone;
}

// ---------------------------------------------------------------------------------------------
// The state between levels: after its first k levels a solve depends on nothing but x, the
// basis of the directions left, the hard rows and their working set (and the budget left). Another
// workspace of the same capacity, given a problem whose first k levels are the same, continues
// from there.

void HlspWorkspace::take_snapshot(int levels, const HlspResult& result) {
  const int rows = level_offset_[levels];
  snapshot_levels_ = levels;
  snapshot_problem_ = problem_;
  snapshot_settings_ = *settings_;
  snapshot_x_ = x_;
  snapshot_basis_.leftCols(free_) = basis_.leftCols(free_);
  snapshot_free_ = free_;
  std::copy_n(side_.begin(), rows, snapshot_side_.begin());
  std::copy_n(active_hard_.begin(), num_active_hard_, snapshot_active_hard_.begin());
  std::copy_n(hard_ids_.begin(), num_hard_, snapshot_hard_ids_.begin());
  snapshot_num_active_hard_ = num_active_hard_;
  snapshot_num_hard_ = num_hard_;
  snapshot_iterations_ = result.iterations;
  std::copy_n(result.levels.begin(), levels, snapshot_reports_.begin());
}

bool HlspWorkspace::can_resume_from(const HlspWorkspace& source, const HlspProblem& problem) const {
  const int levels = source.snapshot_levels_;
  if (levels == 0 || source.snapshot_problem_ == nullptr || levels > problem.num_levels() ||
      source.num_variables_ != num_variables_ || source.max_levels_ != max_levels_ ||
      !(source.snapshot_settings_ == *settings_)) {
    return false;
  }
  // The same row ids: general then bound rows per level (the equality capacity does not matter).
  for (std::size_t k = 0; k < capacity_.size(); ++k) {
    if (source.capacity_[k].max_inequalities != capacity_[k].max_inequalities ||
        source.capacity_[k].max_bounds != capacity_[k].max_bounds) {
      return false;
    }
  }
  // The kept levels must be the same, number for number (the problem they came from must not
  // have changed since: HlspSolver::solve_resumed's contract).
  auto same = [](const auto& a, const auto& b) { return a.size() == b.size() && a == b; };
  for (int k = 0; k < levels; ++k) {
    const HlspLevel& a = problem.level(k);
    const HlspLevel& b = source.snapshot_problem_->level(k);
    if (a.damping != b.damping || !same(a.A(), b.A()) || !same(a.b(), b.b()) ||
        !same(a.C(), b.C()) || !same(a.lower(), b.lower()) || !same(a.upper(), b.upper()) ||
        !same(a.bound_index(), b.bound_index()) ||
        !same(a.bound_coefficient(), b.bound_coefficient()) ||
        !same(a.bound_lower(), b.bound_lower()) || !same(a.bound_upper(), b.bound_upper())) {
      return false;
    }
  }
  return true;
}

void HlspWorkspace::resume_from(const HlspWorkspace& source, HlspResult& result) {
  const int levels = source.snapshot_levels_;
  const int rows = level_offset_[levels];
  x_ = source.snapshot_x_;
  free_ = source.snapshot_free_;
  basis_.leftCols(free_) = source.snapshot_basis_.leftCols(free_);
  std::copy_n(source.snapshot_side_.begin(), rows, side_.begin());
  num_active_hard_ = source.snapshot_num_active_hard_;
  num_hard_ = source.snapshot_num_hard_;
  std::copy_n(source.snapshot_active_hard_.begin(), num_active_hard_, active_hard_.begin());
  std::copy_n(source.snapshot_hard_ids_.begin(), num_hard_, hard_ids_.begin());
  // The kept levels count against this solve's budget as they would have in a solve of its own;
  // result.iterations counts only the work done here.
  iterations_left_ -= source.snapshot_iterations_;
  std::copy_n(source.snapshot_reports_.begin(), levels, result.levels.begin());
  // Their final working sets, so a later solve of this workspace on its own starts warm.
  const auto warm_rows = static_cast<std::size_t>(levels) * static_cast<std::size_t>(total_rows_);
  std::copy_n(source.warm_side_.begin(), warm_rows, warm_side_.begin());
  std::copy_n(source.warm_valid_.begin(), levels, warm_valid_.begin());
  result.resumed_levels = levels;
}

// The level's violation ‖r_k(x)‖ and its rows at or beyond a bound, at the returned x (one dot
// product per row for both).
void HlspWorkspace::report_rows(int k, double x_scale, LevelReport& report) const {
  const HlspLevel& lv = problem_->level(k);
  double sum = 0.0;
  const int ne = lv.num_equalities();
  if (ne > 0) {
    double* r = eq_residual_.data();
    for (int i = 0; i < ne; ++i) r[i] = -lv.b()(i);
    detail::gemv_add(ne, num_variables_, 1.0, lv.A().data(), lv.A().outerStride(), x_.data(), r);
    sum += detail::dot(r, r, ne);
  }
  const LevelCapacity& c = capacity_[static_cast<std::size_t>(k)];
  const double feasibility = settings_->feasibility_tolerance;
  int active = 0;
  auto add = [&](int id) {
    const double value = row_dot(id, x_);
    const double v = row_violation(id, value);
    sum += v * v;
    const double tol = feasibility * row_scale(id, x_scale);
    if (value <= row_lower_(id) + tol || value >= row_upper_(id) - tol) ++active;
  };
  for (int i = 0; i < lv.num_inequalities(); ++i) add(level_offset_[k] + i);
  for (int i = 0; i < lv.num_bounds(); ++i) add(level_offset_[k] + c.max_inequalities + i);
  report.violation = std::sqrt(sum);
  report.active_rows = active;
}

void HlspWorkspace::prepare_level(int k) {
  level_ = k;
  const HlspLevel& lv = problem_->level(k);
  damping_ = lv.damping;
  if (free_ > 0) {  // the norms serve the least squares and the fixing, none of which runs at 0
    const int ne = lv.num_equalities();
    const auto A = lv.A();
    double* norm = eq_norm_.data();
    int* index = eq_index_.data();
    for (int i = 0; i < ne; ++i) {
      norm[i] = 0.0;
      index[i] = -1;
    }
    // A row with one non-zero (a task on one variable) is marked by its column: its projection on
    // a basis is a row of that basis. -2: more than one non-zero.
    for (int l = 0; l < num_variables_; ++l) {
      const double* col = A.data() + l * A.outerStride();
      for (int i = 0; i < ne; ++i) {
        norm[i] += col[i] * col[i];
        if (col[i] != 0.0) index[i] = index[i] == -1 ? l : -2;
      }
    }
    for (int i = 0; i < ne; ++i) norm[i] = std::sqrt(norm[i]);
  }
  // hard_ids_ (the unfixed rows of the levels above, ascending) is extended by finish_level.
  // Local pointers: a store through signed char may alias every member, which would otherwise
  // be reloaded after each one (the same in the loops below that write side_).
  signed char* side = side_.data();
  const unsigned char* used = row_used_.data();
  const unsigned char* equal = row_equal_.data();
  int* soft = soft_ids_.data();
  int count = 0;
  for (int id = level_offset_[k]; id < level_offset_[k + 1]; ++id) {
    if (used[id] != 0) {
      soft[count++] = id;
      side[id] = equal[id] != 0 ? 1 : 0;
    }
  }
  num_soft_ = count;
  x_start_ = x_;
  x_scale_ = std::max(1.0, x_.lpNorm<Eigen::Infinity>());
  factor_valid_ = false;
  hard_valid_ = false;
}

void HlspWorkspace::set_hard_active(const int* ids, const signed char* sides, int count) {
  for (int j = 0; j < num_active_hard_; ++j) side_[active_hard_[j]] = 0;
  num_active_hard_ = 0;
  for (int j = 0; j < count; ++j) {
    active_hard_[num_active_hard_++] = ids[j];
    side_[ids[j]] = sides[j];
  }
  factor_valid_ = false;
  hard_valid_ = false;
}

// Tries the previous tick's final working set of this level: solve the equality-constrained
// problem it defines and keep its minimiser when it respects every other hard row.
bool HlspWorkspace::try_warm_jump(int k) {
  const signed char* warm = &warm_side_[static_cast<std::size_t>(k) * total_rows_];
  signed char* side = side_.data();
  int* active = active_hard_.data();
  const int* hard = hard_ids_.data();
  const int* soft = soft_ids_.data();
  const unsigned char* equal = row_equal_.data();
  const double* lower = row_lower_.data();
  const double* upper = row_upper_.data();
  const int saved_count = num_active_hard_;
  saved_count_ = saved_count;
  for (int j = 0; j < saved_count; ++j) {
    saved_ids_[j] = active[j];
    saved_sides_[j] = side[active[j]];
    side[active[j]] = 0;
  }
  int count = 0;
  for (int j = 0, nh = num_hard_; j < nh; ++j) {
    const int id = hard[j];
    const signed char s = warm[id];
    if (s != 0 && std::isfinite(s > 0 ? upper[id] : lower[id])) {
      active[count++] = id;
      side[id] = s;
    }
  }
  num_active_hard_ = count;
  for (int j = 0, ns = num_soft_; j < ns; ++j) {
    const int id = soft[j];
    if (equal[id] != 0) continue;
    const signed char s = warm[id];
    side[id] = s != 0 && std::isfinite(s > 0 ? upper[id] : lower[id]) ? s : 0;
  }
  // The minimiser of that working set; hard rows it violates join the set on the violated side
  // and the jump is repeated (a few times at most). Any point that satisfies every hard row with
  // its working set at their bounds is a valid start: the multipliers then release what is wrong.
  // The rows join the factorisation in place (one reflector each, one least-squares QR a
  // round) instead of a refactorisation of the whole working set.
  factor_valid_ = false;
  hard_valid_ = false;
  factorize();
  for (int attempt = 0; attempt < kWarmRepairs; ++attempt) {
    compute_step();
    x_trial_ = x_ + p_;
    if (!x_trial_.allFinite()) break;
    int violated = 0;
    for (int j = 0; j < num_hard_; ++j) {
      const int id = hard_ids_[j];
      if (side_[id] != 0) continue;
      const double value = row_dot(id, x_trial_);
      if (row_violation(id, value) > settings_->feasibility_tolerance * row_scale(id, x_scale_)) {
        kept_ids_[violated] = id;
        kept_sides_[violated++] = value > row_upper_(id) ? 1 : -1;
      }
    }
    if (violated == 0) {
      x_ = x_trial_;
      return true;
    }
    const int data_rows = ls_data_rows();
    int added = 0;
    for (int j = 0; j < violated; ++j) {
      side_[kept_ids_[j]] = kept_sides_[j];
      if (reflect_in_hard_row(kept_ids_[j], data_rows)) {
        ++added;
      } else {
        side_[kept_ids_[j]] = 0;  // implied by the active rows: it stays at its bound anyway
      }
    }
    if (added > 0) {
      refactor_least_squares(data_rows);
      continue;
    }
    // All of them depend on the active rows, whose bounds force the violation: the first one,
    // v = Σ c_j a_j (rows signed by their side, coordinates R c in the rotated basis), takes the
    // place of an active row j with c_j > 0, which moving v back moves to its feasible side.
    // A swap puts about one violated row right: with more of them than rounds left, the repair
    // would only run out of rounds (a start from the level's starting point is cheaper).
    const int h = num_hard_rank_;
    if (h == 0 || h != num_active_hard_ || violated >= kWarmRepairs - attempt) break;
    const int v = kept_ids_[0];
    side_[v] = kept_sides_[0];
    double* c = gz_.data();
    row_project(v, rotated_, 0, h, c, 1);
    if (side_[v] < 0) {
      for (int j = 0; j < h; ++j) c[j] = -c[j];
    }
    detail::solve_upper(hard_qr_.data(), hard_qr_.outerStride(), h, c);
    int leave = -1;
    double largest = 0.0;
    for (int j = 0; j < h; ++j) {
      const double weight = c[j] * row_norm_(active_hard_[j]);
      if (weight > largest && row_equal_[active_hard_[j]] == 0) {
        largest = weight;
        leave = j;
      }
    }
    if (leave < 0 || !(largest > settings_->rank_tolerance * row_norm_(v))) {
      side_[v] = 0;
      break;
    }
    side_[active_hard_[leave]] = 0;
    active_hard_[leave] = v;
    factor_valid_ = false;
    hard_valid_ = false;
    factorize();
  }
  for (int j = 0; j < num_active_hard_; ++j) side_[active_hard_[j]] = 0;
  num_active_hard_ = 0;
  // Back to the level's starting point, which satisfies every hard row. Its working set may be
  // any set of rows at their bound there: the rows active at the end of the previous level that
  // the previous tick also kept (those it released would most likely be released again, one
  // iteration each), and the soft rows of the previous tick (a soft row may be in the working
  // set anywhere: its slack absorbs the difference). x is still the starting point.
  int kept = 0;
  for (int j = 0; j < saved_count; ++j) {
    if (warm[saved_ids_[j]] == saved_sides_[j]) {
      kept_ids_[kept] = saved_ids_[j];
      kept_sides_[kept++] = saved_sides_[j];
    }
  }
  set_hard_active(kept_ids_.data(), kept_sides_.data(), kept);
  return false;
}

// Back to the level's cold start: its starting point, no soft row in the working set but the
// equal-bound ones, and the hard rows active at the end of the previous level.
void HlspWorkspace::restart_level_cold() {
  x_ = x_start_;
  for (int j = 0; j < num_soft_; ++j) {
    const int id = soft_ids_[j];
    side_[id] = row_equal_[id] != 0 ? 1 : 0;
  }
  set_hard_active(saved_ids_.data(), saved_sides_.data(), saved_count_);
  activate_violated_soft();
  restarted_cold_ = true;
}

// A soft row outside its interval is put in the working set on that side: its slack absorbs the
// difference, so the point stays feasible for the level's QP in (x, w).
void HlspWorkspace::activate_violated_soft() {
  for (int j = 0; j < num_soft_; ++j) {
    const int id = soft_ids_[j];
    if (side_[id] != 0) continue;
    const double value = row_dot(id, x_);
    const double tol = settings_->feasibility_tolerance * row_scale(id, x_scale_);
    if (value > row_upper_(id) + tol) {
      side_[id] = 1;
      factor_valid_ = false;
    } else if (value < row_lower_(id) - tol) {
      side_[id] = -1;
      factor_valid_ = false;
    }
  }
}

bool HlspWorkspace::solve_level(int k) {
  prepare_level(k);
  if (free_ == 0) return true;
  const HlspLevel& lv = problem_->level(k);
  if (num_soft_ == 0 && lv.num_equalities() == 0 && damping_ == 0.0) return true;  // empty level
  // After a successful jump x is the minimiser of the factorised working set already: go
  // straight to the multipliers unless a soft row had to join the set.
  const bool warm = settings_->warm_start && warm_valid_[k] != 0;
  bool at_minimiser = warm && try_warm_jump(k);
  activate_violated_soft();
  at_minimiser = at_minimiser && factor_valid_;
  // Anti-cycling: a warm-started level that has not settled after two changes per row it can
  // change starts again cold, from the level's starting point and working set (a cold solve
  // reaches the optimum from there; the global cap still bounds the whole solve).
  const int warm_budget = warm ? settings_->warm_changes_per_row * (num_hard_ + num_soft_) + 2 : 0;
  int level_changes = 0;
  bool restarted = !warm;
  for (;;) {
    if (!restarted && level_changes > warm_budget) {
      restart_level_cold();
      restarted = true;
      at_minimiser = false;
    }
    ++level_changes;
    if (!at_minimiser) {
      if (!factor_valid_) factorize();
      compute_step();
      // The part p0 only puts the active hard rows back on their bounds (rounding-size here):
      // take it, and search along the rest, which moves within the active rows' nullspace.
      x_ += p0_;
      p_ -= p0_;
      double alpha = 1.0;
      const int blocking = line_search(alpha);
      if (blocking >= 0) {
        x_.noalias() += alpha * p_;
        side_[blocking] = static_cast<signed char>(row_dot(blocking, p_) > 0.0 ? 1 : -1);
        if (row_level_[blocking] < k) {
          // A hard row joins the factorisation in O(n²) instead of a refactorisation.
          if (!(factor_valid_ && append_hard_row(blocking))) {
            active_hard_[num_active_hard_++] = blocking;
            factor_valid_ = false;
            hard_valid_ = false;
          }
        } else if (!ls_insert_soft(blocking)) {
          factor_valid_ = false;
        }
        if (--iterations_left_ <= 0) return false;
        continue;
      }
      x_ += p_;
    }
    at_minimiser = false;
    const int release = worst_multiplier();
    if (release < 0) return true;
    bool updated = false;  // the factorisation was updated in place
    if (row_level_[release] < k) {
      int j = 0;
      while (active_hard_[j] != release) ++j;
      if (hard_valid_ && num_active_hard_ == num_hard_rank_) {
        remove_hard_row(j);  // O(h·(h + n)) instead of a refactorisation
        updated = ls_prepend_free_column();
      } else {
        for (; j + 1 < num_active_hard_; ++j) active_hard_[j] = active_hard_[j + 1];
        --num_active_hard_;
        hard_valid_ = false;
      }
    }
    const signed char old_side = side_[release];
    side_[release] = 0;
    if (row_level_[release] == k) {
      // A soft row pulled inside its interval at one side may lie beyond the other (a warm set
      // from another problem, or a narrow interval): it changes side instead of leaving, as an
      // inactive soft row must lie inside its interval (its slack is zero there).
      const double value = row_dot(release, x_);
      const double tol = settings_->feasibility_tolerance * row_scale(release, x_scale_);
      if (value > row_upper_(release) + tol) {
        side_[release] = 1;
      } else if (value < row_lower_(release) - tol) {
        side_[release] = -1;
      }
      // A change of side keeps the row (only its target moves); a release removes it.
      updated = side_[release] != 0 || ls_remove_soft(release, old_side);
    }
    if (!updated) factor_valid_ = false;
    if (--iterations_left_ <= 0) return false;
  }
}

// Factorises the working set: hard rows (QR of their projection on the free basis) and the
// least-squares rows of the level in what remains free.
void HlspWorkspace::factorize() {
  const HlspLevel& lv = problem_->level(level_);
  const int d = free_;
  const double rank_tol = settings_->rank_tolerance;
  // The hard part (and the rotated basis) only changes with the hard working set; a change of
  // soft rows refactorises the least-squares part alone.
  if (!hard_valid_) {
    rotated_.leftCols(d) = basis_.leftCols(d);
    int r = 0;
    int kept = 0;
    for (int j = 0; j < num_active_hard_; ++j) {
      const int id = active_hard_[j];
      if (r >= d) {
        side_[id] = 0;
        continue;
      }
      if (!project_hard_row(id, r, rank_tol)) {
        side_[id] = 0;  // implied by the rows before it: it stays at its bound anyway
        continue;
      }
      active_hard_[kept++] = id;
      ++r;
    }
    num_active_hard_ = kept;
    num_hard_rank_ = r;
    hard_valid_ = true;
  }
  const int r = num_hard_rank_;
  const int free_cols = d - r;
  const int ne = lv.num_equalities();
  int m = 0;
  if (free_cols > 0) {
    for (int i = 0; i < ne; ++i) {
      project_equality(i, rotated_, r, free_cols, ls_copy_.data() + i, ls_copy_.outerStride());
    }
    m = ne;
    for (int j = 0; j < num_soft_; ++j) {
      const int id = soft_ids_[j];
      if (side_[id] == 0) continue;
      row_project(id, rotated_, r, free_cols, ls_copy_.row(m).data(),
                  static_cast<int>(ls_copy_.outerStride()));
      ++m;
    }
  }
  refactor_least_squares(m);
}

// out[j·out_stride] = (equality row i) · basis[:, first + j] for j < columns.
void HlspWorkspace::project_equality(int i, const Eigen::MatrixXd& basis, int first, int columns,
                                     double* out, long out_stride) {
  if (columns <= 0) return;
  const auto A = problem_->level(level_).A();
  const long ldb = basis.outerStride();
  const double* b = basis.data() + first * ldb;
  const int index = eq_index_[i];
  if (index >= 0) {
    const double a = A(i, index);
    for (int j = 0; j < columns; ++j) out[j * out_stride] = a * b[j * ldb + index];
    return;
  }
  // A row of the column-major A is strided: copy it, then contiguous (vectorised) dots.
  double* row = work_.data();
  for (int l = 0; l < num_variables_; ++l) row[l] = A(i, l);
  detail::project_row(row, num_variables_, b, ldb, columns, out, out_stride);
}

// Hard row `id` (signed by its side) joins the r rows of the hard factorisation: its
// coordinates in the rotated basis give column r of R (entries above the diagonal), the rest one
// Householder reflector (kept below the diagonal) that is applied to the free columns of the
// rotated basis. False (nothing changed) when the row depends on the rows before it (what is
// left is below `tolerance` of its norm).
bool HlspWorkspace::project_hard_row(int id, int r, double tolerance) {
  const int d = free_;
  double* col = hard_qr_.col(r).data();
  row_project(id, rotated_, 0, d, col, 1);
  if (side_[id] < 0) {
    for (int i = 0; i < d; ++i) col[i] = -col[i];
  }
  if (std::sqrt(detail::dot(col + r, col + r, d - r)) <= tolerance * row_norm_(id)) return false;
  col[r] = detail::make_reflector(col + r, d - r, hard_tau_(r));
  const long ldr = rotated_.outerStride();
  detail::reflect_right(rotated_.data() + r * ldr, ldr, num_variables_, d - r, col + r + 1,
                        hard_tau_(r), work_.data());
  return true;
}

// Removes the hard row at position j of the factorisation: the columns of R after it shift left
// (upper Hessenberg), Givens rotations on consecutive rows make R triangular again and turn the
// same pairs of rotated columns; the last hard column becomes the first free one. O(h·(h + n)).
void HlspWorkspace::remove_hard_row(int j) {
  const int h = num_hard_rank_;
  const int n = num_variables_;
  for (int c = j; c + 1 < h; ++c) {
    double* dst = hard_qr_.col(c).data();
    const double* src = hard_qr_.col(c + 1).data();
    for (int i = 0; i <= c + 1; ++i) dst[i] = src[i];
    active_hard_[c] = active_hard_[c + 1];
  }
  for (int i = j; i + 1 < h; ++i) {
    const double a = hard_qr_(i, i);
    const double b = hard_qr_(i + 1, i);
    const double r = std::hypot(a, b);
    if (r == 0.0) continue;
    const double cs = a / r;
    const double sn = b / r;
    for (int c = i; c + 1 < h; ++c) {
      const double top = hard_qr_(i, c);
      const double bottom = hard_qr_(i + 1, c);
      hard_qr_(i, c) = cs * top + sn * bottom;
      hard_qr_(i + 1, c) = -sn * top + cs * bottom;
    }
    hard_qr_(i + 1, i) = 0.0;
    double* u = rotated_.col(i).data();
    double* v = rotated_.col(i + 1).data();
    for (int l = 0; l < n; ++l) {
      const double x = u[l];
      const double y = v[l];
      u[l] = cs * x + sn * y;
      v[l] = -sn * x + cs * y;
    }
  }
  num_hard_rank_ = h - 1;
  num_active_hard_ = h - 1;
}

// Adds hard row `id` (its side already set) to a valid factorisation: one more reflector for
// the hard rows, the same reflector applied to the rotated basis and to the least-squares
// matrix, whose first free column then leaves. False (nothing changed) when the row depends on
// the active rows or the factorisation cannot take it; the caller refactorises.
bool HlspWorkspace::append_hard_row(int id) {
  const int data_rows = ls_data_rows();
  if (!reflect_in_hard_row(id, data_rows)) return false;
  refactor_least_squares(data_rows);
  return true;
}

// The least-squares rows without the damping block.
int HlspWorkspace::ls_data_rows() const {
  const int free_cols = free_ - num_hard_rank_;
  return ls_rows_ - (damping_ > 0.0 && ls_rows_ > 0 ? free_cols : 0);
}

// append_hard_row without the least-squares QR: the first `data_rows` rows of ls_copy_ are
// updated, the caller refactorises them (once for several rows).
bool HlspWorkspace::reflect_in_hard_row(int id, int data_rows) {
  const int d = free_;
  const int r = num_hard_rank_;
  if (r >= d || num_active_hard_ != r) return false;
  double* work = work_.data();
  if (!project_hard_row(id, r, settings_->rank_tolerance)) return false;
  const double* essential = hard_qr_.col(r).data() + r + 1;
  active_hard_[num_active_hard_++] = id;
  num_hard_rank_ = r + 1;

  const int old_cols = d - r;
  const int new_cols = old_cols - 1;
  if (new_cols > 0 && data_rows > 0) {
    detail::reflect_right(ls_copy_.data(), ls_copy_.outerStride(), data_rows, old_cols, essential,
                          hard_tau_(r), work);
    for (int j = 0; j < new_cols; ++j)
      ls_copy_.col(j).head(data_rows) = ls_copy_.col(j + 1).head(data_rows);
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// In-place updates of the least-squares part. ls_copy_ holds the level's rows in the free
// coordinates (equalities, then the active soft rows in soft_ids_ order, then the damping
// block); a change of one row or one free column edits it and refactorises from it, which saves
// projecting every row again (O(m n f)).

int HlspWorkspace::soft_position(int id) const {
  int p = problem_->level(level_).num_equalities();
  for (int j = 0; j < num_soft_ && soft_ids_[j] != id; ++j) p += side_[soft_ids_[j]] != 0 ? 1 : 0;
  return p;
}

void HlspWorkspace::refactor_least_squares(int data_rows) {
  const int free_cols = free_ - num_hard_rank_;
  if (free_cols == 0) data_rows = 0;
  const HlspLevel& lv = problem_->level(level_);
  double max_norm = damping_;
  for (int i = 0; i < lv.num_equalities(); ++i) max_norm = std::max(max_norm, eq_norm_(i));
  for (int j = 0; j < num_soft_; ++j) {
    if (side_[soft_ids_[j]] != 0) max_norm = std::max(max_norm, row_norm_(soft_ids_[j]));
  }
  int m = data_rows;
  if (damping_ > 0.0 && free_cols > 0) {
    ls_copy_.block(m, 0, free_cols, free_cols).setIdentity();
    ls_copy_.block(m, 0, free_cols, free_cols) *= damping_;
    m += free_cols;
  }
  ls_rows_ = m;
  ls_rank_ = 0;
  ls_tolerance_ = settings_->rank_tolerance * max_norm;
  if (m > 0) {
    ls_.topLeftCorner(m, free_cols) = ls_copy_.topLeftCorner(m, free_cols);
    ls_weight_.head(free_cols).setOnes();
    ls_rank_ = detail::pivoted_qr(ls_.topLeftCorner(m, free_cols), ls_tau_.data(), ls_perm_.data(),
                                  ls_weight_.data(), ls_tolerance_, work_.data());
  }
  // The pivoted triangle's diagonal decreases: its first over its last entry estimates κ.
  ls_condition_ = ls_rank_ > 0 ? std::abs(ls_(0, 0) / ls_(ls_rank_ - 1, ls_rank_ - 1)) : 1.0;
  factor_valid_ = true;
}

// Soft row `id` (its side just set) joins the least-squares rows.
bool HlspWorkspace::ls_insert_soft(int id) {
  const int free_cols = free_ - num_hard_rank_;
  if (!factor_valid_ || free_cols == 0) return false;
  const int data_rows = ls_rows_ - (damping_ > 0.0 ? free_cols : 0);
  const int p = soft_position(id);
  for (int c = 0; c < free_cols; ++c) {
    double* col = ls_copy_.col(c).data();
    for (int i = data_rows; i > p; --i) col[i] = col[i - 1];
  }
  row_project(id, rotated_, num_hard_rank_, free_cols, ls_copy_.data() + p,
              static_cast<int>(ls_copy_.outerStride()));
  refactor_least_squares(data_rows + 1);
  return true;
}

// Soft row `id`, which was in the working set on `old_side`, leaves the least-squares rows.
bool HlspWorkspace::ls_remove_soft(int id, signed char old_side) {
  const int free_cols = free_ - num_hard_rank_;
  if (!factor_valid_ || free_cols == 0 || old_side == 0) return false;
  const int data_rows = ls_rows_ - (damping_ > 0.0 ? free_cols : 0);
  const int p = soft_position(id);
  for (int c = 0; c < free_cols; ++c) {
    double* col = ls_copy_.col(c).data();
    for (int i = p; i + 1 < data_rows; ++i) col[i] = col[i + 1];
  }
  refactor_least_squares(data_rows - 1);
  return true;
}

// After remove_hard_row: the rotated column at num_hard_rank_ became the first free one.
bool HlspWorkspace::ls_prepend_free_column() {
  const int free_cols = free_ - num_hard_rank_;
  const int old_cols = free_cols - 1;
  if (!factor_valid_ || old_cols == 0) return false;
  const int data_rows = ls_rows_ - (damping_ > 0.0 ? old_cols : 0);
  for (int c = free_cols - 1; c > 0; --c) {
    ls_copy_.col(c).head(data_rows) = ls_copy_.col(c - 1).head(data_rows);
  }
  const HlspLevel& lv = problem_->level(level_);
  const int ne = lv.num_equalities();
  const double* column = rotated_.col(num_hard_rank_).data();
  double* out = ls_copy_.col(0).data();
  for (int i = 0; i < ne; ++i) out[i] = 0.0;
  detail::gemv_add(ne, num_variables_, 1.0, lv.A().data(), lv.A().outerStride(), column, out);
  int m = ne;
  for (int j = 0; j < num_soft_; ++j) {
    const int id = soft_ids_[j];
    if (side_[id] != 0) row_project(id, rotated_, num_hard_rank_, 1, out + m++, 1);
  }
  refactor_least_squares(data_rows);
  return true;
}

void HlspWorkspace::solve_least_squares(Eigen::VectorXd& rhs, Eigen::VectorXd& z) {
  const int free_cols = free_ - num_hard_rank_;
  z.head(free_cols).setZero();
  if (ls_rank_ == 0) return;
  detail::apply_qt(ls_, ls_rows_, ls_rank_, ls_tau_.data(), rhs.head(ls_rows_), work_.data());
  detail::solve_upper(ls_.data(), ls_.outerStride(), ls_rank_, rhs.data());
  for (int j = 0; j < ls_rank_; ++j) z(ls_perm_[j]) = rhs(j);
}

// p_ ← the step from x_ to the minimiser of the level's objective on the working set.
void HlspWorkspace::compute_step() {
  const HlspLevel& lv = problem_->level(level_);
  const int d = free_;
  const int h = num_hard_rank_;
  const int free_cols = d - h;
  // Hard rows onto their bounds: Rᵀ y = t.
  for (int j = 0; j < h; ++j) {
    const int id = active_hard_[j];
    const double s = side_[id];
    double t = s * (active_bound(id) - row_dot(id, x_));
    for (int i = 0; i < j; ++i) t -= hard_qr_(i, j) * y_(i);
    y_(j) = t / hard_qr_(j, j);
  }
  const int n = num_variables_;
  const long ldr = rotated_.outerStride();
  p0_.setZero();
  detail::gemv_add(n, h, 1.0, rotated_.data(), ldr, y_.data(), p0_.data());
  xp_ = x_ + p0_;
  if (free_cols == 0 || ls_rows_ == 0) {
    p_ = p0_;
    return;
  }
  const int ne = lv.num_equalities();
  int m = 0;
  if (ne > 0) {
    rhs_.head(ne) = lv.b();
    detail::gemv_add(ne, n, -1.0, lv.A().data(), lv.A().outerStride(), xp_.data(), rhs_.data());
  }
  m = ne;
  for (int j = 0; j < num_soft_; ++j) {
    const int id = soft_ids_[j];
    if (side_[id] == 0) continue;
    rhs_(m++) = active_bound(id) - row_dot(id, xp_);
  }
  if (damping_ > 0.0) {
    g_ = xp_ - x_start_;
    detail::gemv_transposed(n, free_cols, rotated_.data() + h * ldr, ldr, g_.data(),
                            rhs_.data() + m);
    rhs_.segment(m, free_cols) *= -damping_;
    m += free_cols;
  }
  res_.head(m) = rhs_.head(m);
  solve_least_squares(rhs_, z_);
  // One step of iterative refinement on the least-squares system, unless its triangle is well
  // conditioned: Householder QR is backward stable, so the forward error is then at rounding
  // level already (at most about κ²·u ≤ 1e-8 relative for κ ≤ kRefineCondition).
  if (ls_condition_ > kRefineCondition) {
    detail::gemv_add(m, free_cols, -1.0, ls_copy_.data(), ls_copy_.outerStride(), z_.data(),
                     res_.data());
    solve_least_squares(res_, dz_);
    z_.head(free_cols) += dz_.head(free_cols);
  }
  p_ = p0_;
  detail::gemv_add(n, free_cols, 1.0, rotated_.data() + h * ldr, ldr, z_.data(), p_.data());
}

// Largest step in [0, 1] along p_ keeping every inactive hard and soft row inside its interval;
// returns the blocking row or -1 for a full step.
int HlspWorkspace::line_search(double& alpha) const {
  alpha = 1.0;
  int blocking = -1;
  const double p_norm = p_.norm();
  if (p_norm <= 1e-15 * x_scale_) return -1;  // a rounding-size step cannot leave any interval
  const double rank_tol = settings_->rank_tolerance;
  auto check = [&](int id) {
    if (side_[id] != 0) return;
    const double rate = row_dot(id, p_);
    if (std::abs(rate) <= rank_tol * row_norm_(id) * p_norm) return;
    const double bound = rate > 0.0 ? row_upper_(id) : row_lower_(id);
    if (!std::isfinite(bound)) return;
    const double step = std::max(0.0, (bound - row_dot(id, x_)) / rate);
    if (step < alpha) {
      alpha = step;
      blocking = id;
    }
  };
  for (int j = 0; j < num_hard_; ++j) check(hard_ids_[j]);
  for (int j = 0; j < num_soft_; ++j) check(soft_ids_[j]);
  return blocking;
}

// The working-set row whose multiplier has the most negative sign (as a force ‖row‖·λ), or -1
// when the point is optimal. A soft row's multiplier is its own residual.
int HlspWorkspace::worst_multiplier() {
  const HlspLevel& lv = problem_->level(level_);
  const int h = num_hard_rank_;
  // Gradient of ½‖residuals‖² + ½ρ²‖x − x_start‖².
  // Multipliers below dual_tolerance times the gradient the data can produce (‖row‖ times the
  // row's scale) are rounding noise, not a reason to release a row.
  const int n = num_variables_;
  double scale = 0.0;
  double force_scale = 0.0;
  if (damping_ > 0.0) {
    g_ = damping_ * damping_ * (x_ - x_start_);
    scale = damping_ * damping_ * x_scale_;
    force_scale = damping_ * damping_ * (x_ - x_start_).norm();
  } else {
    g_.setZero();
  }
  const int ne = lv.num_equalities();
  if (ne > 0) {
    const auto A = lv.A();
    double* r = eq_residual_.data();
    for (int i = 0; i < ne; ++i) r[i] = -lv.b()(i);
    detail::gemv_add(ne, n, 1.0, A.data(), A.outerStride(), x_.data(), r);
    for (int l = 0; l < n; ++l) g_(l) += detail::dot(A.data() + l * A.outerStride(), r, ne);
    for (int i = 0; i < ne; ++i) {
      const double norm = eq_norm_(i);
      scale = std::max(scale, norm * (norm * x_scale_ + std::abs(lv.b()(i))));
      force_scale += std::abs(r[i]) * norm;
    }
  }
  for (int j = 0; j < num_soft_; ++j) {
    const int id = soft_ids_[j];
    if (side_[id] == 0) continue;
    const double w = row_dot(id, x_) - active_bound(id);
    row_axpy(id, w, g_);
    scale = std::max(scale, row_norm_(id) * row_scale(id, x_scale_));
    force_scale += std::abs(w) * row_norm_(id);
  }
  const double threshold = -(settings_->dual_tolerance * force_scale + kRoundingMultiplier * scale);
  int worst = -1;
  double worst_force = threshold;
  for (int j = 0; j < num_soft_; ++j) {
    const int id = soft_ids_[j];
    if (side_[id] == 0 || row_equal_[id] != 0) continue;
    const double force = side_[id] * (row_dot(id, x_) - active_bound(id)) * row_norm_(id);
    if (force < worst_force) {
      worst_force = force;
      worst = id;
    }
  }
  if (h == 0) return worst;
  detail::gemv_transposed(n, h, rotated_.data(), rotated_.outerStride(), g_.data(), gz_.data());
  auto lambda = gz_.head(h);
  lambda = -lambda;
  detail::solve_upper(hard_qr_.data(), hard_qr_.outerStride(), h, lambda.data());
  for (int j = 0; j < h; ++j) {
    const int id = active_hard_[j];
    if (row_equal_[id] != 0) continue;
    const double force = lambda(j) * row_norm_(id);
    if (force < worst_force) {
      worst_force = force;
      worst = id;
    }
  }
  return worst;
}

// Records the level's outcome and restricts the lower levels to the set that keeps it: its
// equality rows and violated rows are fixed (removed from the free basis), its satisfied rows
// become hard inequalities, those at a bound enter the next level's working set.
void HlspWorkspace::finish_level(int k, LevelReport& report) {
  const HlspLevel& lv = problem_->level(k);
  signed char* warm = &warm_side_[static_cast<std::size_t>(k) * total_rows_];
  const signed char* side = side_.data();
  const int* hard = hard_ids_.data();
  const int* soft = soft_ids_.data();
  for (int j = 0, nh = num_hard_; j < nh; ++j) warm[hard[j]] = side[hard[j]];
  for (int j = 0, ns = num_soft_; j < ns; ++j) warm[soft[j]] = side[soft[j]];
  warm_valid_[k] = 1;

  int count = 0;
  for (int i = 0; i < lv.num_equalities(); ++i) fixed_ids_[count++] = -1 - i;
  for (int j = 0; j < num_soft_; ++j) {
    const int id = soft_ids_[j];
    const double violation = row_violation(id, row_dot(id, x_));
    const bool violated = violation > settings_->feasibility_tolerance * row_scale(id, x_scale_);
    if (violated || row_equal_[id] != 0) {
      fixed_ids_[count++] = id;
      row_fixed_[id] = 1;
      side_[id] = 0;
    } else if (side_[id] != 0) {
      active_hard_[num_active_hard_++] = id;
    }
  }
  const int before = free_;
  fix_rows_in_basis(count);
  report.rank = before - free_;
  // The level's rows left unfixed are hard rows of every level below.
  for (int j = 0; j < num_soft_; ++j) {
    if (row_fixed_[soft_ids_[j]] == 0) hard_ids_[num_hard_++] = soft_ids_[j];
  }
}

void HlspWorkspace::fix_rows_in_basis(int count) {
  const int d = free_;
  if (count == 0 || d == 0) return;
  // Any orthonormal basis of the free directions will do. The rotated basis of the level's last
  // factorisation is one, and the least-squares matrix already holds the equality rows in its
  // free columns: only the h hard columns are left to project.
  const bool rotated = hard_valid_;
  const Eigen::MatrixXd& source = rotated ? rotated_ : basis_;
  const int known = rotated && factor_valid_ && d > num_hard_rank_ ? d - num_hard_rank_ : 0;
  const int project = d - known;
  for (int c = 0; c < count; ++c) {
    const int id = fixed_ids_[c];
    double* out = fix_qr_.col(c).data();
    if (id < 0) {
      // A row of the column-major A is strided: copy it, then contiguous (vectorised) dots.
      const int i = -1 - id;
      project_equality(i, source, 0, project, out, 1);
      const double* known_row = ls_copy_.data() + i;
      const long ld = ls_copy_.outerStride();
      for (int j = 0; j < known; ++j) out[project + j] = known_row[j * ld];
      const double norm = eq_norm_(i);
      fix_weight_(c) = norm > 0.0 ? 1.0 / norm : 0.0;
    } else {
      row_project(id, source, 0, d, out, 1);
      fix_weight_(c) = 1.0 / row_norm_(id);
    }
  }
  const int rank =
      detail::pivoted_qr(fix_qr_.topLeftCorner(d, count), fix_tau_.data(), fix_perm_.data(),
                         fix_weight_.data(), settings_->rank_tolerance, work_.data());
  if (rank == 0) return;
  free_ = d - rank;
  // No level below needs the basis when no direction is left or this is the last level.
  if (rank == d || level_ + 1 >= problem_->num_levels()) return;
  if (rotated) basis_.swap(rotated_);  // pointer swap, no allocation: rotated_ is rebuilt anyway
  detail::apply_q_right(fix_qr_, d, rank, fix_tau_.data(), basis_.leftCols(d), work_.data());
  for (int j = 0; j + rank < d; ++j) basis_.col(j) = basis_.col(j + rank);
}

// ---------------------------------------------------------------------------------------------

HlspSolver::HlspSolver(const HlspCapacity& capacity, const HlspSettings& settings)
    : settings_(settings), workspace_(std::make_unique<HlspWorkspace>(capacity)) {
  result_.x = Eigen::VectorXd::Zero(capacity.num_variables);
  result_.levels.resize(capacity.levels.size());
  result_.num_levels = 0;
}

HlspSolver::~HlspSolver() = default;
HlspSolver::HlspSolver(HlspSolver&&) noexcept = default;
HlspSolver& HlspSolver::operator=(HlspSolver&&) noexcept = default;

void HlspSolver::reset_warm_start() {
  workspace_->reset_warm_start();
}

const HlspResult& HlspSolver::solve(const HlspProblem& problem) {
  return run(problem, 0, nullptr);
}

const HlspResult& HlspSolver::solve(const HlspProblem& problem, int keep_levels) {
  return run(problem, keep_levels, nullptr);
}

const HlspResult& HlspSolver::solve_resumed(const HlspProblem& problem, const HlspSolver& source) {
  return run(problem, 0, &source);
}

const HlspResult& HlspSolver::run(const HlspProblem& problem, int keep_levels,
                                  const HlspSolver* source) {
  const auto start = std::chrono::steady_clock::now();
  workspace_->drop_snapshot();  // also when the solve below is refused: its state is not kept
  result_.error = settings_.validate();
  result_.invalid_level = -1;
  if (result_.error == HlspError::kNone && !workspace_->fits(problem)) {
    result_.error = problem.num_variables() != static_cast<int>(result_.x.size())
                        ? HlspError::kSizeMismatch
                        : HlspError::kCapacityExceeded;
  }
  // The workspace screens the input while it copies the rows and validates only on suspicion.
  if (result_.error == HlspError::kNone)
    result_.error = workspace_->solve(problem, settings_, result_, keep_levels,
                                      source != nullptr ? source->workspace_.get() : nullptr);
  if (result_.error != HlspError::kNone) result_.status = HlspStatus::kInvalidInput;
  result_.solve_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return result_;
}

}  // namespace ahqp::solver
