// Test-side description of a hierarchy as plain dense rows, independent of the solver's storage,
// plus its conversion into an HlspProblem.
#pragma once

#include <ahqp/solver/hlsp_problem.hpp>

#include <Eigen/Dense>

#include <limits>
#include <vector>

namespace ahqp::solver::testing {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct DenseRow {
  Eigen::RowVectorXd c;
  double lower = -kInf;
  double upper = kInf;
};

struct DenseLevel {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  std::vector<DenseRow> rows;  // inequality rows; those with one non-zero go in as bound rows
};

struct DenseHierarchy {
  int n = 0;
  std::vector<DenseLevel> levels;
};

inline int single_nonzero(const Eigen::RowVectorXd& c) {
  int index = -1;
  for (int j = 0; j < c.size(); ++j) {
    if (c(j) != 0.0) {
      if (index >= 0) return -1;
      index = j;
    }
  }
  return index;
}

inline HlspCapacity capacity_of(const DenseHierarchy& h) {
  HlspCapacity capacity;
  capacity.num_variables = h.n;
  for (const DenseLevel& level : h.levels) {
    LevelCapacity c;
    c.max_equalities = static_cast<int>(level.A.rows());
    for (const DenseRow& row : level.rows)
      (single_nonzero(row.c) >= 0 ? c.max_bounds : c.max_inequalities)++;
    capacity.levels.push_back(c);
  }
  return capacity;
}

/// Writes `h` into `problem` (whose capacities must be large enough) and selects its row counts.
inline void fill_problem(const DenseHierarchy& h, HlspProblem& problem) {
  problem.set_num_levels(static_cast<int>(h.levels.size()));
  for (std::size_t k = 0; k < h.levels.size(); ++k) {
    const DenseLevel& level = h.levels[k];
    HlspLevel& out = problem.level(static_cast<int>(k));
    int general = 0;
    int bounds = 0;
    for (const DenseRow& row : level.rows) (single_nonzero(row.c) >= 0 ? bounds : general)++;
    out.resize(static_cast<int>(level.A.rows()), general, bounds);
    out.A() = level.A;
    out.b() = level.b;
    int g = 0;
    int s = 0;
    for (const DenseRow& row : level.rows) {
      const int index = single_nonzero(row.c);
      if (index >= 0) {
        out.bound_index()(s) = index;
        out.bound_coefficient()(s) = row.c(index);
        out.bound_lower()(s) = row.lower;
        out.bound_upper()(s) = row.upper;
        ++s;
      } else {
        out.C().row(g) = row.c;
        out.lower()(g) = row.lower;
        out.upper()(g) = row.upper;
        ++g;
      }
    }
  }
}

inline HlspProblem make_problem(const DenseHierarchy& h) {
  HlspProblem problem(capacity_of(h));
  fill_problem(h, problem);
  return problem;
}

/// ‖r_k(x)‖ by the definition of FORMAT.md.
inline double dense_violation(const DenseLevel& level, const Eigen::VectorXd& x) {
  double sum = (level.A * x - level.b).squaredNorm();
  for (const DenseRow& row : level.rows) {
    const double v = row.c.dot(x);
    if (v < row.lower) sum += (row.lower - v) * (row.lower - v);
    if (v > row.upper) sum += (v - row.upper) * (v - row.upper);
  }
  return std::sqrt(sum);
}

/// check-hlsp's level scale: largest ‖row‖·max(1,|x_ref|∞) + |rhs| over the equality rows and
/// the inequality rows active or violated at x_ref.
inline double dense_scale(const DenseLevel& level, const Eigen::VectorXd& x_ref) {
  const double xs = std::max(1.0, x_ref.lpNorm<Eigen::Infinity>());
  double s = 0.0;
  for (int i = 0; i < level.A.rows(); ++i)
    s = std::max(s, level.A.row(i).norm() * xs + std::abs(level.b(i)));
  for (const DenseRow& row : level.rows) {
    const double rn = row.c.norm() * xs;
    const double v = row.c.dot(x_ref);
    for (double bound : {row.lower, row.upper}) {
      if (!std::isfinite(bound)) continue;
      const bool near = std::abs(v - bound) <= 1e-7 * (rn + std::abs(bound));
      const bool outside = (bound == row.lower && v < bound) || (bound == row.upper && v > bound);
      if (near || outside) s = std::max(s, rn + std::abs(bound));
    }
  }
  return s;
}

}  // namespace ahqp::solver::testing
