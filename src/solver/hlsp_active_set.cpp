// One level's primal active-set method: its working sets (warm jump, cold restart), the line
// search, the multipliers and the closing of the level (docs/solver.md, "Algorithm", "Warm start").
#include "dense_kernels.hpp"
#include "hlsp_workspace.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ahqp::solver {

namespace {
// Multiplier noise floor, relative to the largest gradient the level's data can produce.
constexpr double kRoundingMultiplier = 1e-14;
// Rounds of "add the violated hard rows and jump again" a warm start may take.
constexpr int kWarmRepairs = 8;
}  // namespace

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
  // The hard factorisation the closed level kept (its rotated basis is this level's basis).
  hard_valid_ = kept_hard_;
  kept_hard_ = false;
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
  if (hard_valid_ && update_kept_hard(warm)) {
    used_kept_ = true;
  } else {
    hard_valid_ = false;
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
  }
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
  if (!warm) hard_valid_ = false;  // a kept factorisation serves the warm start only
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

// Largest step in [0, 1] along p_ keeping every inactive hard and soft row inside its interval;
// returns the blocking row or -1 for a full step.
int HlspWorkspace::line_search(double& alpha) const {
  alpha = 1.0;
  int blocking = -1;
  const double p_norm = p_.norm();
  if (p_norm <= 1e-15 * x_scale_) return -1;  // a rounding-size step cannot leave any interval
  const double rank_tol = settings_->rank_tolerance;
  const double hard_tol = std::max(rank_tol, kHardDependence);
  const int k = level_;
  auto check = [&](int id) {
    if (side_[id] != 0) return;
    const double rate = row_dot(id, p_);
    const double tol = row_level_[id] < k ? hard_tol : rank_tol;
    if (std::abs(rate) <= tol * row_norm_(id) * p_norm) return;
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
  // The factorisation holds exactly the hard working set (the level's own rows join below).
  const bool hard_factorised = hard_valid_ && num_active_hard_ == num_hard_rank_;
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
  rank_certified_ = false;
  fix_rows_in_basis(count, hard_factorised);
  report.rank = before - free_;
  report.rank_certified = rank_certified_;
  // The level's rows left unfixed are hard rows of every level below.
  for (int j = 0; j < num_soft_; ++j) {
    if (row_fixed_[soft_ids_[j]] == 0) hard_ids_[num_hard_++] = soft_ids_[j];
  }
}

}  // namespace ahqp::solver
