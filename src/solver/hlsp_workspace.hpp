// Every buffer one solve of the hierarchy needs, sized once from the capacity (internal).
#pragma once

#include <ahqp/solver/hlsp_problem.hpp>
#include <ahqp/solver/hlsp_result.hpp>
#include <ahqp/solver/hlsp_settings.hpp>

#include "dense_kernels.hpp"

#include <Eigen/Core>

#include <vector>

namespace ahqp::solver {

// A hard row whose projection on the free directions keeps less than this fraction of its norm
// depends on the active rows (at least; rank_tolerance may ask for more): it does not join the
// factorisation, and a step whose rate on it is below this fraction of ‖row‖·‖p‖ does not stop at
// it. The rounding of the rotated basis grows with the levels and the active rows' conditioning:
// on humanoid ticks (bench/solver/humanoid) limits that depend on active ones kept 3.6e-12 and
// 1.7e-10 of their norm; taken as independent, the first moved x by 1.6 across another limit, the
// second gave multipliers of 1e10 and a posture level that was not optimal (docs/solver.md).
inline constexpr double kHardDependence = 1e-9;

/// The inequality rows of all levels (general rows then bound rows, per level) share one index,
/// the row id, laid out by the capacity so that it is stable from tick to tick.
class HlspWorkspace {
 public:
  explicit HlspWorkspace(const HlspCapacity& capacity);

  /// Solves `problem` into `result`, or returns what HlspProblem::validate() finds wrong with it
  /// (the rows are screened while they are copied; result and warm start are then untouched).
  /// With keep_levels > 0 the state after the first keep_levels levels is kept for another
  /// workspace's resumed solve (the caller drops the previous one first); with `source`, levels
  /// that match the state `source` kept are taken from it instead of being solved again (see
  /// HlspSolver::solve_resumed). Never allocates.
  HlspError solve(const HlspProblem& problem, const HlspSettings& settings, HlspResult& result,
                  int keep_levels = 0, const HlspWorkspace* source = nullptr);
  void reset_warm_start();
  /// Forgets the state a solve kept for resumed solves.
  void drop_snapshot() { snapshot_levels_ = 0; }

  bool fits(const HlspProblem& problem) const;

 private:
  // --- rows ---
  // (Defined below the class: the three source files of the workspace all inline them.)
  double row_dot(int id, const Eigen::VectorXd& v) const;
  void row_project(int id, const Eigen::MatrixXd& basis, int first_column, int columns, double* out,
                   int out_stride) const;
  void row_axpy(int id, double scale, Eigen::VectorXd& v) const;
  double active_bound(int id) const { return side_[id] > 0 ? row_upper_(id) : row_lower_(id); }
  // ‖row‖·x_scale + the larger finite |bound|: what feasibility_tolerance is relative to.
  double row_scale(int id, double x_scale) const {
    return row_norm_(id) * x_scale + row_bound_scale_(id);
  }
  static double interval_scale(double lower, double upper);
  double row_violation(int id, double value) const {
    if (value < row_lower_(id)) return row_lower_(id) - value;
    if (value > row_upper_(id)) return value - row_upper_(id);
    return 0.0;
  }

  // --- the state between levels, for a resumed solve ---
  void take_snapshot(int levels, const HlspResult& result);
  bool can_resume_from(const HlspWorkspace& source, const HlspProblem& problem) const;
  void resume_from(const HlspWorkspace& source, HlspResult& result);

  // --- one level ---
  bool solve_level(int k);
  void prepare_level(int k);
  void set_hard_active(const int* ids, const signed char* sides, int count);
  bool try_warm_jump(int k);
  void restart_level_cold();
  void activate_violated_soft();
  void factorize();
  bool project_hard_row(int id, int r, double tolerance);
  void project_equality(int i, const Eigen::MatrixXd& basis, int first, int columns, double* out,
                        long out_stride);
  void project_equalities(const Eigen::MatrixXd& basis, int first, int columns, double* out,
                          long row_stride, long column_stride);
  void remove_hard_row(int j);
  bool append_hard_row(int id);
  bool reflect_in_hard_row(int id, int data_rows);
  int ls_data_rows() const;
  void compute_step();
  int soft_position(int id) const;
  void refactor_least_squares(int data_rows);
  bool ls_insert_soft(int id);
  bool ls_remove_soft(int id, signed char old_side);
  bool ls_prepend_free_column();
  void solve_least_squares(Eigen::VectorXd& rhs, Eigen::VectorXd& z);
  int line_search(double& alpha) const;
  int worst_multiplier();
  void finish_level(int k, LevelReport& report);
  void fix_rows_in_basis(int count, bool hard_factorised);
  bool fix_rows_keeping_hard(int count);
  void update_basis_blocked(int d, int r);
  bool fixed_rows_span_all(int count);
  void weigh_fixed_rows(int count);
  bool fixed_rows_certified(int count);
  void certify_fixed_rows(int count);
  bool update_kept_hard(const signed char* warm);
  void report_rows(int k, double x_scale, LevelReport& report) const;

  int num_variables_ = 0;
  int max_levels_ = 0;
  int total_rows_ = 0;
  std::vector<LevelCapacity> capacity_;
  std::vector<int> level_offset_;  // first row id of each level (size max_levels_ + 1)

  // Per-solve context.
  const HlspProblem* problem_ = nullptr;
  const HlspSettings* settings_ = nullptr;
  int level_ = 0;
  int iterations_left_ = 0;
  double damping_ = 0.0;
  double x_scale_ = 1.0;

  // Per row id.
  std::vector<int> row_level_, row_local_;
  std::vector<unsigned char> row_is_bound_, row_used_, row_fixed_, row_equal_, row_mark_;
  Eigen::VectorXd row_lower_, row_upper_, row_norm_;
  Eigen::VectorXd row_bound_scale_;     // the larger finite |bound| of each row
  std::vector<int> row_index_;          // a bound row's variable, -1 for a general row
  Eigen::VectorXd row_coefficient_;     // a bound row's coefficient
  Eigen::MatrixXd dense_rows_;          // n × rows: general row id in column id (contiguous)
  std::vector<signed char> side_;       // working set: 0 inactive, -1 at lower, +1 at upper
  std::vector<signed char> warm_side_;  // [level * total_rows_ + id] at the end of that level
  std::vector<unsigned char> warm_valid_;

  // Row lists of the current level.
  std::vector<int> hard_ids_;  // rows of higher levels kept as inequalities
  int num_hard_ = 0;
  std::vector<int> soft_ids_;  // inequality rows of this level
  int num_soft_ = 0;
  std::vector<int> active_hard_;  // working set among hard rows, in factorisation order
  int num_active_hard_ = 0;
  std::vector<int> saved_ids_;  // the hard working set at the start of the level
  int saved_count_ = 0;
  bool restarted_cold_ = false;  // the current level was restarted by the anti-cycling guard
  bool kept_hard_ = false;       // the closed level left its hard factorisation for the next
  bool used_kept_ = false;       // the current level's warm start updated that factorisation
  bool rank_certified_ = false;  // the closed level's rank came from a kept certificate
  std::vector<signed char> saved_sides_;
  std::vector<int> kept_ids_;   // scratch of try_warm_jump
  std::vector<int> order_ids_;  // scratch of factorize
  std::vector<signed char> kept_sides_;
  std::vector<int> fixed_ids_;  // rows to fix at the end of a level (-1 - i: equality row i)

  // Geometry: x = point, columns 0..free_-1 of basis_ span the directions left by solved levels.
  Eigen::VectorXd eq_norm_;              // of the current level's equality rows
  std::vector<int> eq_index_;            // the column of a row with one non-zero, else negative
  mutable Eigen::VectorXd eq_residual_;  // scratch for A x − b
  Eigen::VectorXd x_, x_start_, x_trial_, p_, p0_, xp_, g_, gz_, y_, z_, dz_, rhs_, res_, work_;
  Eigen::MatrixXd basis_;  // n × n, orthonormal columns
  int free_ = 0;
  Eigen::MatrixXd hard_qr_;  // QR of (rows of the hard working set · basis)ᵀ: n × n
  Eigen::VectorXd hard_tau_;
  int num_hard_rank_ = 0;
  Eigen::MatrixXd rotated_;  // basis · Q_hard: first h columns span the hard rows, the rest is free
  Eigen::MatrixXd ls_, ls_copy_;  // least-squares matrix of the level in the free coordinates
  Eigen::VectorXd ls_tau_, ls_weight_;
  std::vector<int> ls_perm_;
  int ls_rows_ = 0;
  int ls_rank_ = 0;
  double ls_tolerance_ = 0.0;
  double ls_condition_ = 1.0;  // diagonal ratio of the least-squares triangle
  bool factor_valid_ = false;
  bool hard_valid_ = false;  // the hard part of the factorisation (hard_qr_, rotated_) is current
  Eigen::MatrixXd fix_qr_;   // n × (largest row count of a level)
  Eigen::VectorXd fix_tau_, fix_weight_;
  std::vector<int> fix_perm_;
  // The full-rank test of a level's fixed rows (fixed_rows_span_all): the weighted rows
  // (rows × n), their Gram matrix (n × n), and per level the solves to skip it after it failed.
  Eigen::MatrixXd gram_rows_, gram_, gram_copy_;
  std::vector<int> gram_skip_;
  // Per level, the certificate kept across ticks (docs/solver.md, "Fixed rows certified across
  // ticks"): the weighted fixed rows it was made for (count × n, levels whose capacity holds at
  // least n rows), their ids, a proven lower bound on their smallest singular value (0: none).
  std::vector<Eigen::MatrixXd> span_rows_;
  std::vector<int> span_ids_;  // [level * largest level + c]
  std::vector<int> span_count_;
  std::vector<double> span_sigma_;
  int span_stride_ = 0;

  // The state after the first snapshot_levels_ levels of the last solve (0: none kept): what the
  // next level starts from, the problem and settings it came from, and those levels' reports.
  int snapshot_levels_ = 0;
  const HlspProblem* snapshot_problem_ = nullptr;
  HlspSettings snapshot_settings_;
  Eigen::VectorXd snapshot_x_;
  Eigen::MatrixXd snapshot_basis_;
  int snapshot_free_ = 0;
  std::vector<signed char> snapshot_side_;
  std::vector<int> snapshot_active_hard_, snapshot_hard_ids_;
  int snapshot_num_active_hard_ = 0;
  int snapshot_num_hard_ = 0;
  int snapshot_iterations_ = 0;      // iterations the kept levels took
  bool snapshot_kept_hard_ = false;  // with the hard factorisation (rotated basis = basis)
  int snapshot_hard_rank_ = 0;
  Eigen::MatrixXd snapshot_hard_qr_;
  std::vector<LevelReport> snapshot_reports_;
};

// Row access. A row id is a general row of C or a bound row of its level.

inline double HlspWorkspace::row_dot(int id, const Eigen::VectorXd& v) const {
  const int index = row_index_[id];
  if (index >= 0) return row_coefficient_(id) * v(index);
  return detail::dot(dense_rows_.col(id).data(), v.data(), num_variables_);
}

inline void HlspWorkspace::row_project(int id, const Eigen::MatrixXd& basis, int first_column,
                                       int columns, double* out, int out_stride) const {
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

inline void HlspWorkspace::row_axpy(int id, double scale, Eigen::VectorXd& v) const {
  const int index = row_index_[id];
  if (index >= 0) {
    v(index) += scale * row_coefficient_(id);
  } else {
    const double* row = dense_rows_.col(id).data();
    for (int l = 0; l < num_variables_; ++l) v(l) += scale * row[l];
  }
}

}  // namespace ahqp::solver
