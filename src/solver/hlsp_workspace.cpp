// The workspace: buffers sized once, the rows copied and screened, the solve level by level,
// the state kept between levels for a resumed solve and the report (docs/solver.md).
#include "hlsp_workspace.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ahqp::solver {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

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
  row_mark_.assign(rows, 0);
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
  order_ids_.assign(rows + 1, 0);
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
  gram_rows_.setZero(std::max(largest_level, 1), n);
  gram_.setZero(n, n);
  gram_copy_.setZero(n, n);
  gram_skip_.assign(static_cast<std::size_t>(std::max(max_levels_, 1)), 0);
  span_stride_ = largest_level + 1;
  span_rows_.resize(static_cast<std::size_t>(std::max(max_levels_, 1)));
  for (int k = 0; k < max_levels_; ++k) {
    const LevelCapacity& c = capacity_[static_cast<std::size_t>(k)];
    const int rows_k = c.max_equalities + total_rows(c);
    if (rows_k >= n) span_rows_[static_cast<std::size_t>(k)].setZero(rows_k, n);
  }
  span_ids_.assign(static_cast<std::size_t>(std::max(max_levels_, 1)) * span_stride_, 0);
  span_count_.assign(static_cast<std::size_t>(std::max(max_levels_, 1)), 0);
  span_sigma_.assign(static_cast<std::size_t>(std::max(max_levels_, 1)), 0.0);

  snapshot_x_.setZero(n);
  snapshot_basis_.setIdentity(n, n);
  snapshot_hard_qr_.setZero(n, n);
  snapshot_side_.assign(rows, 0);
  snapshot_active_hard_.assign(rows + 1, 0);
  snapshot_hard_ids_.assign(rows + 1, 0);
  snapshot_reports_.resize(static_cast<std::size_t>(std::max(max_levels_, 1)));
}

void HlspWorkspace::reset_warm_start() {
  std::fill(warm_valid_.begin(), warm_valid_.end(), 0);
  std::fill(span_count_.begin(), span_count_.end(), 0);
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
// Row scales.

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
  num_hard_rank_ = 0;
  num_hard_ = 0;
  kept_hard_ = false;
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
    used_kept_ = false;
    const bool complete = solve_level(k);
    report.restarted_cold = restarted_cold_;
    report.kept_factorisation = used_kept_;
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
      report.rank_certified = false;
      if (k > solved) {
        report.iterations = 0;
        report.restarted_cold = false;
        report.kept_factorisation = false;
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
  snapshot_kept_hard_ = kept_hard_;
  snapshot_hard_rank_ = kept_hard_ ? num_hard_rank_ : 0;
  for (int j = 0; j < snapshot_hard_rank_; ++j)
    snapshot_hard_qr_.col(j).head(j + 1) = hard_qr_.col(j).head(j + 1);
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
  // The kept hard factorisation: its rotated basis is the basis.
  kept_hard_ = source.snapshot_kept_hard_;
  if (kept_hard_) {
    num_hard_rank_ = source.snapshot_hard_rank_;
    rotated_.leftCols(free_) = basis_.leftCols(free_);
    for (int j = 0; j < num_hard_rank_; ++j)
      hard_qr_.col(j).head(j + 1) = source.snapshot_hard_qr_.col(j).head(j + 1);
  }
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

}  // namespace ahqp::solver
