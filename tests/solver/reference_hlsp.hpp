// A slow, simple reference for the hierarchy, written separately from the solver: per level it
// enumerates every active pattern of the inequality rows (each one inactive, at its lower or at
// its upper bound), solves each equality-constrained least-squares problem for its minimum-norm
// minimiser with complete orthogonal decompositions, keeps the candidates that respect the
// higher levels' inequalities, and takes the least true objective. The least-norm point of the
// level's optimal set is one of the candidates (its active pattern gives it), so the enumeration
// is exact. The set kept for the lower levels follows FORMAT.md: equality rows and violated rows
// keep their values, satisfied rows stay inequalities. Only for small problems (3^rows patterns).
#pragma once

#include "dense_hierarchy.hpp"

#include <ahqp/solver/hlsp_result.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace ahqp::solver::testing {

struct ReferenceSolution {
  Eigen::VectorXd x;
  std::vector<double> violation;
};

namespace detail {

// Minimum-norm minimiser of ‖M x − m‖² subject to E x = f; false when E x = f has no solution.
inline bool min_norm_constrained_ls(const Eigen::MatrixXd& E, const Eigen::VectorXd& f,
                                    const Eigen::MatrixXd& M, const Eigen::VectorXd& m, int n,
                                    Eigen::VectorXd& x) {
  constexpr double kRank = 1e-10;
  Eigen::VectorXd x_particular = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd Z = Eigen::MatrixXd::Identity(n, n);
  if (E.rows() > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::VectorXd& s = svd.singularValues();
    const double largest = s.size() > 0 ? s(0) : 0.0;
    int rank = 0;
    const double row_scale = std::max(1.0, E.rowwise().norm().maxCoeff());
    while (rank < s.size() && s(rank) > kRank * std::max(row_scale, largest)) ++rank;
    const Eigen::VectorXd utf = svd.matrixU().leftCols(rank).transpose() * f;
    x_particular = svd.matrixV().leftCols(rank) * (utf.array() / s.head(rank).array()).matrix();
    const double scale = 1.0 + f.lpNorm<Eigen::Infinity>() +
                         E.cwiseAbs().maxCoeff() * x_particular.lpNorm<Eigen::Infinity>();
    if ((E * x_particular - f).lpNorm<Eigen::Infinity>() > 1e-8 * scale) return false;
    Z = svd.matrixV().rightCols(n - rank);
  }
  x = x_particular;
  if (Z.cols() == 0 || M.rows() == 0) return true;
  // Minimum-norm least squares in the nullspace by SVD, singular values judged against the
  // scale of M itself (directions that E already fixes leave only rounding in M Z).
  const Eigen::MatrixXd MZ = M * Z;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(MZ, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  const double threshold = kRank * std::max(1.0, M.rowwise().norm().maxCoeff());
  const Eigen::VectorXd utm = svd.matrixU().transpose() * (m - M * x_particular);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(Z.cols());
  for (int i = 0; i < s.size(); ++i) {
    if (s(i) > threshold) z += svd.matrixV().col(i) * (utm(i) / s(i));
  }
  x += Z * z;
  return true;
}

inline double distance(const DenseRow& row, double value) {
  if (value < row.lower) return row.lower - value;
  if (value > row.upper) return value - row.upper;
  return 0.0;
}

inline double row_tolerance(const DenseRow& row, const Eigen::VectorXd& x) {
  double bound = 0.0;
  if (std::isfinite(row.lower)) bound = std::abs(row.lower);
  if (std::isfinite(row.upper)) bound = std::max(bound, std::abs(row.upper));
  return 1e-9 * (row.c.norm() * std::max(1.0, x.lpNorm<Eigen::Infinity>()) + bound);
}

}  // namespace detail

inline ReferenceSolution reference_solve(const DenseHierarchy& h) {
  const int n = h.n;
  Eigen::MatrixXd E(0, n);  // rows kept at their value by the solved levels
  Eigen::VectorXd f(0);
  std::vector<DenseRow> hard;  // satisfied inequality rows of the solved levels
  ReferenceSolution out;
  out.x = Eigen::VectorXd::Zero(n);
  for (const DenseLevel& level : h.levels) {
    const int num_hard = static_cast<int>(hard.size());
    const int num_soft = static_cast<int>(level.rows.size());
    const int total = num_hard + num_soft;
    std::vector<int> pattern(static_cast<std::size_t>(total), 0);  // 0 inactive, 1 lower, 2 upper
    double best = std::numeric_limits<double>::infinity();
    Eigen::VectorXd best_x = out.x;
    for (;;) {
      bool valid = true;
      for (int i = 0; i < total && valid; ++i) {
        const DenseRow& row = i < num_hard ? hard[i] : level.rows[i - num_hard];
        if (pattern[i] == 1 && !std::isfinite(row.lower)) valid = false;
        if (pattern[i] == 2 && !std::isfinite(row.upper)) valid = false;
        if (pattern[i] == 2 && row.lower == row.upper) valid = false;  // same as lower
      }
      if (valid) {
        int ne = 0;
        int nm = 0;
        for (int i = 0; i < total; ++i) {
          if (pattern[i] != 0) (i < num_hard ? ne : nm)++;
        }
        Eigen::MatrixXd Eq(E.rows() + ne, n);
        Eigen::VectorXd feq(E.rows() + ne);
        Eq.topRows(E.rows()) = E;
        feq.head(E.rows()) = f;
        Eigen::MatrixXd M(level.A.rows() + nm, n);
        Eigen::VectorXd m(level.A.rows() + nm);
        M.topRows(level.A.rows()) = level.A;
        m.head(level.A.rows()) = level.b;
        int e = static_cast<int>(E.rows());
        int r = static_cast<int>(level.A.rows());
        for (int i = 0; i < total; ++i) {
          if (pattern[i] == 0) continue;
          const DenseRow& row = i < num_hard ? hard[i] : level.rows[i - num_hard];
          const double bound = pattern[i] == 1 ? row.lower : row.upper;
          if (i < num_hard) {
            Eq.row(e) = row.c;
            feq(e++) = bound;
          } else {
            M.row(r) = row.c;
            m(r++) = bound;
          }
        }
        Eigen::VectorXd x;
        if (detail::min_norm_constrained_ls(Eq, feq, M, m, n, x)) {
          bool feasible = true;
          for (const DenseRow& row : hard) {
            if (detail::distance(row, row.c.dot(x)) > detail::row_tolerance(row, x))
              feasible = false;
          }
          if (feasible) {
            const double objective = dense_violation(level, x);
            if (objective < best) {
              best = objective;
              best_x = x;
            }
          }
        }
      }
      int i = 0;
      while (i < total && ++pattern[i] == 3) pattern[i++] = 0;
      if (i == total) break;
    }
    out.x = best_x;
    out.violation.push_back(best);
    // Restrict to the set that keeps this level's residual.
    const Eigen::Index rows_before = E.rows();
    std::vector<DenseRow> violated;
    for (const DenseRow& row : level.rows) {
      if (detail::distance(row, row.c.dot(best_x)) > detail::row_tolerance(row, best_x)) {
        violated.push_back(row);
      } else {
        hard.push_back(row);
      }
    }
    E.conservativeResize(rows_before + level.A.rows() + static_cast<Eigen::Index>(violated.size()),
                         n);
    f.conservativeResize(E.rows());
    if (level.A.rows() > 0) {
      E.middleRows(rows_before, level.A.rows()) = level.A;
      f.segment(rows_before, level.A.rows()) = level.A * best_x;
    }
    for (std::size_t i = 0; i < violated.size(); ++i) {
      const Eigen::Index row = rows_before + level.A.rows() + static_cast<Eigen::Index>(i);
      E.row(row) = violated[i].c;
      f(row) = violated[i].c.dot(best_x);
    }
  }
  return out;
}

// Compares the solver with the reference under check-hlsp's rule; returns an empty string or
// what differs.
inline std::string compare_with_reference(const DenseHierarchy& h, const HlspResult& result,
                                          const ReferenceSolution& reference, bool x_unique) {
  if (result.status != HlspStatus::kOptimal)
    return "status " + std::string(to_string(result.status));
  if (!result.x.allFinite()) return "non-finite x";
  for (std::size_t k = 0; k < h.levels.size(); ++k) {
    const double actual = dense_violation(h.levels[k], result.x);
    const double expected = reference.violation[k];
    const double scale = dense_scale(h.levels[k], reference.x);
    const double allowed = std::max(1e-6 * std::max(scale, expected), 1e-12);
    if (std::abs(actual - expected) > allowed) {
      return "level " + std::to_string(k) + ": violation " + std::to_string(actual) +
             ", reference " + std::to_string(expected);
    }
    if (std::abs(result.levels[k].violation - actual) > allowed) {
      return "level " + std::to_string(k) + ": reported violation differs from x's";
    }
  }
  if (x_unique) {
    const double error = (result.x - reference.x).lpNorm<Eigen::Infinity>();
    if (error > 1e-6 * std::max(1.0, reference.x.lpNorm<Eigen::Infinity>())) {
      return "x differs by " + std::to_string(error);
    }
  }
  return {};
}

}  // namespace ahqp::solver::testing
