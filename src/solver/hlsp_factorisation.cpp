// The factorisations of a level's working set and their updates: the hard rows' QR in the
// rotated basis, the least-squares QR of the free coordinates, the step, and the fixed rows' QR
// that shrinks the basis at the end of a level (docs/solver.md, "Algorithm").
#include "dense_kernels.hpp"
#include "hlsp_workspace.hpp"
#include "householder_qr.hpp"

#include <algorithm>
#include <cmath>

namespace ahqp::solver {

namespace {
// Least-squares triangles with a larger diagonal ratio get one step of iterative refinement.
constexpr double kRefineCondition = 1e4;
// A level that fixes at most this many rows keeps the hard factorisation for the next level.
constexpr int kKeepRows = 4;
// The full-rank test of the fixed rows (fixed_rows_span_all) runs from this many free directions
// on (below, the pivoted QR it replaces is cheaper than the Gram matrix), or from
// kSpanMinFreeKept on when that is at least n / kSpanMinFreeKept: there the certificate it leaves
// serves the next solves for O(count·n) each, which is below the QR's O(count·n·d) (scaling-n13's
// last level: 16 rows, about 10 free directions). It certifies a smallest squared singular value
// of the normalised rows of at least kSpanEigenvalue, and after a failure is skipped for
// kSpanRetry solves of that level.
constexpr int kSpanMinFree = 16;
constexpr int kSpanMinFreeKept = 8;
// Up to this many variables only: beyond, the blocking buffers of Eigen's products in the Gram
// matrix and the Cholesky panels leave the stack (EIGEN_STACK_ALLOCATION_LIMIT) and a warm solve
// would allocate (10 allocations in 5 warm solves from n = 128 on, none at n = 120; counted), so
// the pivoted QR decides there.
constexpr int kSpanMaxN = 120;
constexpr double kSpanEigenvalue = 1e-8;
constexpr int kSpanRetry = 8;
// A level that fixes at least this many directions updates the basis in compact WY form, from
// kBlockedBasisMinN variables (below, the products cost more than the passes: the humanoid's 36
// variables, 2–4 % slower) up to kBlockedBasisMaxN: there Eigen's products keep their blocking
// buffers on the stack (checked: no allocation in the warm solves of scaling-n120); elsewhere one
// reflector at a time.
constexpr int kBlockedBasisRank = 8;
constexpr int kBlockedBasisMinN = 48;
constexpr int kBlockedBasisMaxN = 120;

// The rotation [u v] ← [u v]·[[c, −s], [s, c]] on two columns of n entries.
inline void rotate_columns(double* u, double* v, int n, double c, double s) {
  for (int l = 0; l < n; ++l) {
    const double x = u[l];
    const double y = v[l];
    u[l] = c * x + s * y;
    v[l] = -s * x + c * y;
  }
}

// The same rotation on the coordinates (rows a and a + 1) of `count` columns of a matrix.
inline void rotate_coordinates(double* m, long ld, int count, int a, double c, double s) {
  for (int j = 0; j < count; ++j) {
    double* col = m + j * ld;
    const double x = col[a];
    const double y = col[a + 1];
    col[a] = c * x + s * y;
    col[a + 1] = -s * x + c * y;
  }
}
}  // namespace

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
    // Bound rows first: while the basis is still a signed permutation (no level has fixed a
    // direction yet, or only bound rows have) each of them swaps two columns in O(n), and every
    // general row after them reflects only the columns they left, instead of a dense basis.
    int bounds = 0;
    int general = 0;
    for (int j = 0; j < num_active_hard_; ++j) {
      const int id = active_hard_[j];
      if (row_index_[id] >= 0) {
        active_hard_[bounds++] = id;
      } else {
        order_ids_[general++] = id;
      }
    }
    std::copy_n(order_ids_.begin(), general, active_hard_.begin() + bounds);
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
    project_equalities(rotated_, r, free_cols, ls_copy_.data(), 1, ls_copy_.outerStride());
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

// project_equality for every equality row of the level: row i into out[i·row_stride +
// j·column_stride]. Rows with more than one non-zero go four at a time through one pass over the
// basis.
void HlspWorkspace::project_equalities(const Eigen::MatrixXd& basis, int first, int columns,
                                       double* out, long row_stride, long column_stride) {
  if (columns <= 0) return;
  const auto A = problem_->level(level_).A();
  const int ne = static_cast<int>(A.rows());
  const int n = num_variables_;
  const long ldb = basis.outerStride();
  const double* b = basis.data() + first * ldb;
  const double* rows[4];
  double* outs[4];
  int batch = 0;
  for (int i = 0; i < ne; ++i) {
    if (eq_index_[i] >= 0) {
      project_equality(i, basis, first, columns, out + i * row_stride, column_stride);
      continue;
    }
    // A row of the column-major A is strided: copy it (contiguous dots).
    double* row = work_.data() + batch * n;
    for (int l = 0; l < n; ++l) row[l] = A(i, l);
    rows[batch] = row;
    outs[batch] = out + i * row_stride;
    if (++batch == 4) {
      detail::project_rows4(rows, n, b, ldb, columns, outs, column_stride);
      batch = 0;
    }
  }
  for (int k = 0; k < batch; ++k)
    detail::project_row(rows[k], n, b, ldb, columns, outs[k], column_stride);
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
  const double dependence = std::max(tolerance, kHardDependence);
  if (std::sqrt(detail::dot(col + r, col + r, d - r)) <= dependence * row_norm_(id)) return false;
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

void HlspWorkspace::fix_rows_in_basis(int count, bool hard_factorised) {
  const int d = free_;
  if (d == 0) return;
  // (With no free column left, every fixed row lies in the hard rows' span: nothing to keep.)
  const bool keep = hard_factorised && settings_->keep_factorisation && num_hard_rank_ > 0 &&
                    num_hard_rank_ < d && count <= kKeepRows && level_ + 1 < problem_->num_levels();
  if (count == 0) {
    if (keep) fix_rows_keeping_hard(0);
    return;
  }
  // Fixed rows that span all of R^n fix every free direction: the rank is d, no basis is left to
  // update, and their projections and pivoted QR are not needed (the last level of a
  // whole-body stack, a regularisation of every variable, is the common case).
  // A certificate kept from an earlier tick proves it in O(count·n) while the rows stay close to
  // those it was made for (at any number of free directions: the check costs less than the
  // projections of the rows alone).
  if (count >= num_variables_ && fixed_rows_certified(count)) {
    free_ = 0;
    rank_certified_ = true;
    return;
  }
  if (count >= num_variables_ && num_variables_ <= kSpanMaxN &&
      (d >= kSpanMinFree || (d >= kSpanMinFreeKept && kSpanMinFreeKept * d >= num_variables_))) {
    int& skip = gram_skip_[static_cast<std::size_t>(level_)];
    if (skip > 0) {
      --skip;
    } else if (fixed_rows_span_all(count)) {
      free_ = 0;
      return;
    } else {
      skip = kSpanRetry;
    }
  }
  // Any orthonormal basis of the free directions will do. The rotated basis of the level's last
  // factorisation is one, and the least-squares matrix already holds the equality rows in its
  // free columns: only the h hard columns are left to project.
  const bool rotated = hard_valid_;
  const Eigen::MatrixXd& source = rotated ? rotated_ : basis_;
  const int known = rotated && factor_valid_ && d > num_hard_rank_ ? d - num_hard_rank_ : 0;
  const int project = d - known;
  // The equality rows come first in fixed_ids_, in their order.
  project_equalities(source, 0, project, fix_qr_.data(), fix_qr_.outerStride(), 1);
  for (int c = 0; c < count; ++c) {
    const int id = fixed_ids_[c];
    double* out = fix_qr_.col(c).data();
    if (id < 0) {
      const int i = -1 - id;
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
  // When the level fixes few rows, they are fixed in the rotated basis itself and the hard rows'
  // factorisation survives; otherwise (or when a fixed row lies in the hard rows' span) the
  // pivoted QR below goes on from the same coordinates, which the attempt turned with the basis.
  if (keep && rotated && fix_rows_keeping_hard(count)) return;
  const int rank =
      detail::pivoted_qr(fix_qr_.topLeftCorner(d, count), fix_tau_.data(), fix_perm_.data(),
                         fix_weight_.data(), settings_->rank_tolerance, work_.data());
  if (rank == 0) return;
  free_ = d - rank;
  // No level below needs the basis when no direction is left or this is the last level.
  if (rank == d || level_ + 1 >= problem_->num_levels()) return;
  if (rotated) basis_.swap(rotated_);  // pointer swap, no allocation: rotated_ is rebuilt anyway
  if (rank >= kBlockedBasisRank && 2 * rank <= num_variables_ &&
      num_variables_ >= kBlockedBasisMinN && num_variables_ <= kBlockedBasisMaxN) {
    update_basis_blocked(d, rank);
  } else {
    detail::apply_q_right(fix_qr_, d, rank, fix_tau_.data(), basis_.leftCols(d), work_.data());
  }
  for (int j = 0; j + rank < d; ++j) basis_.col(j) = basis_.col(j + rank);
}

// Z ← Z H_0 ⋯ H_{r−1} for the fixed rows' r reflectors (fix_qr_, d coordinates), in compact WY
// form (Schreiber and Van Loan 1989): H_0 ⋯ H_{r−1} = I − V T Vᵀ, V the d × r unit lower
// trapezoidal matrix of the reflectors, T upper triangular (T_ii = τ_i, T[0:i, i] =
// −τ_i T[0:i, 0:i] V[:, 0:i]ᵀ v_i), so Z Q = Z − ((Z V) T) Vᵀ: three matrix products instead of
// one pass over Z per reflector. Only the columns r..d−1 are formed (the first r are the fixed
// directions, which the caller drops). fix_qr_ becomes V in place (R is not needed any more);
// T and the products use the Gram test's buffers, free at this point.
void HlspWorkspace::update_basis_blocked(int d, int r) {
  const int n = num_variables_;
  auto V = fix_qr_.topLeftCorner(d, r);
  for (int i = 0; i < r; ++i) {
    for (int j = 0; j < i; ++j) V(j, i) = 0.0;
    V(i, i) = 1.0;
  }
  auto T = gram_copy_.topLeftCorner(r, r);
  auto t = gram_copy_.block(0, r, r, 1);  // scratch column
  for (int i = 0; i < r; ++i) {
    const double tau = fix_tau_(i);
    if (i > 0) {
      t.topRows(i).noalias() = V.leftCols(i).transpose() * V.col(i);
      for (int a = 0; a < i; ++a) {
        double sum = 0.0;
        for (int b = a; b < i; ++b) sum += T(a, b) * t(b, 0);
        T(a, i) = -tau * sum;
      }
    }
    T(i, i) = tau;
    for (int j = i + 1; j < r; ++j) T(j, i) = 0.0;
  }
  auto W = gram_.topLeftCorner(n, r);
  auto WT = gram_copy_.block(0, r, n, r);
  W.noalias() = basis_.leftCols(d) * V;
  WT.noalias() = W * T.triangularView<Eigen::Upper>();
  basis_.middleCols(r, d - r).noalias() -= WT * V.bottomRows(d - r).transpose();
}

// True when the `count` fixed rows of the level (fixed_ids_), each scaled to unit norm as the
// pivoted QR weighs them, have full column rank n with room to spare: the Cholesky factorisation
// of their Gram matrix G minus kSpanEigenvalue·I succeeds, so λ_min(G) ≥ kSpanEigenvalue up to
// the rounding of G and of the factorisation (both below n·count·u·‖G‖ ≤ 1e-11 at n ≤ 200, as
// ‖G‖ ≤ count). Then σ_min of their projection on any orthonormal basis Z is at least
// σ_min = √kSpanEigenvalue too, and every step of the pivoted QR of (F Z)ᵀ finds a weighted
// column norm of at least σ_min / √count, far above rank_tolerance (which is checked): that QR
// would have found rank d; the rows then also get a certificate for later solves
// (certify_fixed_rows). False otherwise (nothing else is changed). O(n²·count + n³/3), in
// Eigen's blocked kernels, against O(n·d·count + d²·count) for the projections and the QR.
bool HlspWorkspace::fixed_rows_span_all(int count) {
  const int n = num_variables_;
  const double smallest = std::sqrt(kSpanEigenvalue) / std::sqrt(static_cast<double>(count));
  if (!(smallest > 100.0 * settings_->rank_tolerance)) return false;
  weigh_fixed_rows(count);
  const auto rows = gram_rows_.topRows(count);
  gram_.triangularView<Eigen::Lower>().setZero();
  gram_.selfadjointView<Eigen::Lower>().rankUpdate(rows.transpose());
  if (span_rows_[static_cast<std::size_t>(level_)].rows() >= count) {
    gram_copy_.triangularView<Eigen::Lower>() = gram_.triangularView<Eigen::Lower>();
  }
  gram_.diagonal().array() -= kSpanEigenvalue;
  if (!detail::cholesky_lower_blocked(gram_.data(), gram_.outerStride(), n)) return false;
  certify_fixed_rows(count);
  return true;
}

// The fixed rows (fixed_ids_), each scaled to unit norm as the pivoted QR weighs them (a zero row
// stays zero), into the first `count` rows of gram_rows_.
void HlspWorkspace::weigh_fixed_rows(int count) {
  const int n = num_variables_;
  const auto A = problem_->level(level_).A();
  auto rows = gram_rows_.topRows(count);
  // The equality rows come first in fixed_ids_, all of them and in their order (row c is
  // equality c): scaled columns of A, one multiplication an entry.
  int ne = 0;
  while (ne < count && fixed_ids_[ne] < 0) ++ne;
  double* weight = work_.data();
  for (int c = 0; c < ne; ++c) {
    const double norm = eq_norm_(c);
    weight[c] = norm > 0.0 ? 1.0 / norm : 0.0;
  }
  for (int l = 0; l < n; ++l) {
    const double* a = A.data() + l * A.outerStride();
    double* out = rows.data() + l * rows.outerStride();
    for (int c = 0; c < ne; ++c) out[c] = a[c] * weight[c];
  }
  for (int c = ne; c < count; ++c) {
    const int id = fixed_ids_[c];
    const double scale = 1.0 / row_norm_(id);
    if (row_index_[id] >= 0) {
      rows.row(c).setZero();
      rows(c, row_index_[id]) = row_coefficient_(id) * scale;
    } else {
      rows.row(c) = dense_rows_.col(id).transpose() * scale;
    }
  }
}

// After fixed_rows_span_all succeeded (gram_ holds the Cholesky factor L of G − kSpanEigenvalue·I,
// gram_copy_ G itself): a lower bound s on the smallest singular value of the weighted rows F,
// kept with F for the ticks that follow. A few steps of inverse iteration with L estimate λ_min(G)
// from above; the Cholesky factorisation of G − μ·I with μ a quarter of that estimate proves
// λ_min(G) ≥ μ up to the rounding of G and of the factorisation (bounded by
// 4·u·count·n·(count + n), as ‖G‖ ≤ count), hence σ_min(F) ≥ s = √(μ − that bound).
void HlspWorkspace::certify_fixed_rows(int count) {
  const int n = num_variables_;
  const std::size_t k = static_cast<std::size_t>(level_);
  span_count_[k] = 0;
  Eigen::MatrixXd& kept = span_rows_[k];
  if (kept.rows() < count) return;
  const double* L = gram_.data();
  const long ld = gram_.outerStride();
  double* v = work_.data() + count;
  for (int l = 0; l < n; ++l) v[l] = (l % 2 == 0 ? 1.0 : -0.75) + 0.01 * l;  // no special direction
  double estimate = 0.0;
  for (int iteration = 0; iteration < 4; ++iteration) {
    double norm = std::sqrt(detail::dot(v, v, n));
    for (int l = 0; l < n; ++l) v[l] /= norm;
    // v ← (L Lᵀ)⁻¹ v: forward substitution by columns, then the backward one by dots.
    for (int j = 0; j < n; ++j) {
      const double* col = L + j * ld;
      v[j] /= col[j];
      const double s = v[j];
      for (int i = j + 1; i < n; ++i) v[i] -= s * col[i];
    }
    for (int j = n - 1; j >= 0; --j) {
      const double* col = L + j * ld;
      v[j] = (v[j] - detail::dot(col + j + 1, v + j + 1, n - 1 - j)) / col[j];
    }
    norm = std::sqrt(detail::dot(v, v, n));
    if (!(norm > 0.0) || !std::isfinite(norm)) return;
    estimate = 1.0 / norm;  // ≥ λ_min(L Lᵀ) for the normalised v of the step before
  }
  const double mu = 0.25 * (estimate + kSpanEigenvalue);
  const double rounding = 4.0 * std::numeric_limits<double>::epsilon() * count * n * (count + n);
  if (!(mu - rounding > kSpanEigenvalue)) return;  // no better than the test itself
  gram_.triangularView<Eigen::Lower>() = gram_copy_.triangularView<Eigen::Lower>();
  gram_.diagonal().array() -= mu;
  if (!detail::cholesky_lower_blocked(gram_.data(), gram_.outerStride(), n)) return;
  kept.topRows(count) = gram_rows_.topRows(count);
  std::copy_n(fixed_ids_.begin(), count, span_ids_.begin() + static_cast<long>(k) * span_stride_);
  span_sigma_[k] = std::sqrt(mu - rounding);
  span_count_[k] = count;
}

// True when the level's certificate (certify_fixed_rows, an earlier tick) covers its fixed rows:
// the same rows (ids) and, weighted, within s − √kSpanEigenvalue of the rows it was made for in
// the Frobenius norm. As singular values move by at most the spectral norm of a change (Weyl),
// which the Frobenius norm bounds, σ_min(F) ≥ √kSpanEigenvalue: what fixed_rows_span_all proves.
bool HlspWorkspace::fixed_rows_certified(int count) {
  const std::size_t k = static_cast<std::size_t>(level_);
  if (span_count_[k] != count) return false;
  const double smallest = std::sqrt(kSpanEigenvalue) / std::sqrt(static_cast<double>(count));
  if (!(smallest > 100.0 * settings_->rank_tolerance)) return false;
  const int* ids = span_ids_.data() + static_cast<long>(k) * span_stride_;
  for (int c = 0; c < count; ++c) {
    if (ids[c] != fixed_ids_[c]) return false;
  }
  weigh_fixed_rows(count);
  const double distance = (gram_rows_.topRows(count) - span_rows_[k].topRows(count)).norm();
  // The computed norm is within a relative 1e-12 of the exact one at these sizes.
  return distance * (1.0 + 1e-12) <= span_sigma_[k] - std::sqrt(kSpanEigenvalue);
}

// ---------------------------------------------------------------------------------------------
// The hard factorisation kept across a level transition (docs/solver.md, "Kept factorisation").
// The rotated basis Y = [hard columns | free columns] of the closed level, with the h active hard
// rows lower triangular on the hard columns, becomes the next level's basis: each fixed direction
// f (the fixed row of largest remaining norm) is first reflected within the free columns onto the
// first of them, then carried by h Givens rotations across the hard columns to the front, which
// moves every hard row one column to the right and leaves it lower triangular there. The
// directions in front are then dropped: what remains is a basis of the set the level leaves, with
// the hard rows factorised in it. O(n·(d + h)) per fixed direction instead of O(h·n·d) for the
// next level's factorisation.

// Fixes the `count` rows whose coordinates on the rotated basis are in fix_qr_. False when a
// fixed row has no room left in the free columns: the rotated basis and the coordinates were then
// turned alike, and the caller's pivoted QR goes on from them.
bool HlspWorkspace::fix_rows_keeping_hard(int count) {
  const int n = num_variables_;
  const int d = free_;
  const int h = num_hard_rank_;
  const long ldr = rotated_.outerStride();
  const long ldh = hard_qr_.outerStride();
  const long ldc = fix_qr_.outerStride();
  double* C = fix_qr_.data();
  double* H = hard_qr_.data();
  double* Y = rotated_.data();
  double* work = work_.data();
  // Below its diagonal a column of hard_qr_ holds reflector data: clear it, so that every column
  // is the hard row's coordinates on all d columns of Y.
  for (int j = 0; j < h; ++j) {
    for (int i = j + 1; i < d; ++i) H[i + j * ldh] = 0.0;
  }
  int* used = fix_perm_.data();
  for (int c = 0; c < count; ++c) used[c] = 0;
  const double tolerance2 = settings_->rank_tolerance * settings_->rank_tolerance;
  int t = 0;  // directions fixed so far: columns [0, t) of Y
  for (;;) {
    int best = -1;
    double best_norm = tolerance2;
    for (int c = 0; c < count; ++c) {
      if (used[c] != 0) continue;
      const double* col = C + c * ldc;
      const double weighted =
          detail::dot(col + t, col + t, d - t) * fix_weight_(c) * fix_weight_(c);
      if (weighted > best_norm) {
        best_norm = weighted;
        best = c;
      }
    }
    if (best < 0) break;
    const int first_free = t + h;
    if (first_free >= d) return false;  // f lies in the hard rows' span: no room to carry it
    double* f = C + best * ldc;
    // The free part of f onto the first free column.
    const int free_len = d - first_free;
    double tau = 0.0;
    const double beta = detail::make_reflector(f + first_free, free_len, tau);
    if (tau != 0.0) {
      detail::reflect_right(Y + first_free * ldr, ldr, n, free_len, f + first_free + 1, tau, work);
      for (int c = 0; c < count; ++c) {
        if (c != best && used[c] == 0)
          detail::reflect(f + first_free + 1, tau, C + c * ldc + first_free, free_len);
      }
    }
    f[first_free] = beta;
    for (int i = first_free + 1; i < d; ++i) f[i] = 0.0;
    // Carry it to column t: rotations of the column pairs (a, a + 1), a = t + h − 1 … t.
    for (int a = first_free - 1; a >= t; --a) {
      const double r = std::hypot(f[a], f[a + 1]);
      if (r == 0.0) continue;
      const double cs = f[a] / r;
      const double sn = f[a + 1] / r;
      rotate_columns(Y + a * ldr, Y + (a + 1) * ldr, n, cs, sn);
      rotate_coordinates(C, ldc, count, a, cs, sn);
      rotate_coordinates(H, ldh, h, a, cs, sn);
      f[a + 1] = 0.0;
    }
    used[best] = 1;
    ++t;
  }
  // Hard row j now lies on columns [0, t + j]; with its entry there below the dependence
  // threshold it depends on the fixed rows and the rows before it: the factorisation is dropped
  // (the next level factorises its working set in the new basis).
  bool independent = true;
  const double dependence = std::max(settings_->rank_tolerance, kHardDependence);
  for (int j = 0; j < h && independent; ++j) {
    independent = std::abs(H[t + j + j * ldh]) > dependence * row_norm_(active_hard_[j]);
  }
  free_ = d - t;
  if (t > 0) {
    for (int j = 0; j < free_; ++j) rotated_.col(j) = rotated_.col(j + t);
  }
  basis_.leftCols(free_) = rotated_.leftCols(free_);
  if (independent && t > 0) {
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i <= j; ++i) H[i + j * ldh] = H[i + t + j * ldh];
    }
  }
  kept_hard_ = independent;
  return true;
}

// The kept factorisation becomes the warm working set of this level (sides of the previous set
// already cleared, saved in saved_ids_ / saved_sides_): rows that leave are removed by Givens
// rotations, rows that join are appended by one reflector each. False (nothing changed) when
// that would cost more than factorising the warm set afresh.
bool HlspWorkspace::update_kept_hard(const signed char* warm) {
  const int n = num_variables_;
  const int d = free_;
  const int h = num_hard_rank_;
  signed char* side = side_.data();
  unsigned char* mark = row_mark_.data();
  int count = 0;
  for (int j = 0; j < num_hard_; ++j) {
    const int id = hard_ids_[j];
    const signed char s = warm[id];
    if (s != 0 && std::isfinite(s > 0 ? row_upper_(id) : row_lower_(id))) {
      kept_ids_[count] = id;
      kept_sides_[count++] = s;
    }
  }
  for (int c = 0; c < count; ++c) side[kept_ids_[c]] = kept_sides_[c];
  double update_cost = 0.0;
  int stay = 0;
  for (int j = 0; j < h; ++j) {
    const int id = active_hard_[j];
    if (side[id] == saved_sides_[j]) {
      mark[id] = 1;
      ++stay;
    } else {
      update_cost += 6.0 * (h - 1 - j) * (n + h);
    }
  }
  update_cost += static_cast<double>(count - stay) * (2.0 * n * d + 4.0 * n * (d - stay));
  double refactor_cost = 0.0;
  for (int r = 0; r < std::min(count, d); ++r) refactor_cost += 2.0 * n * d + 4.0 * n * (d - r);
  if (update_cost >= refactor_cost) {
    for (int j = 0; j < h; ++j) mark[active_hard_[j]] = 0;
    for (int c = 0; c < count; ++c) side[kept_ids_[c]] = 0;
    return false;
  }
  num_active_hard_ = h;
  for (int j = h - 1; j >= 0; --j) {
    if (mark[active_hard_[j]] == 0) remove_hard_row(j);
  }
  for (int c = 0; c < count; ++c) {
    const int id = kept_ids_[c];
    if (mark[id] != 0) {
      mark[id] = 0;
      continue;
    }
    if (!reflect_in_hard_row(id, 0)) side[id] = 0;  // implied by the active rows
  }
  hard_valid_ = true;
  return true;
}

}  // namespace ahqp::solver
