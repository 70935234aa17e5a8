// Seeded generator of small random hierarchies of the kinds the solver must handle: generic,
// rank-deficient (repeated and combined rows), conflicting levels, badly scaled rows, simple
// bounds, empty levels, equal bounds, one-sided rows.
#pragma once

#include "dense_hierarchy.hpp"

#include <random>

namespace ahqp::solver::testing {

enum class RandomKind { kGeneric, kRankDeficient, kConflicting, kBadlyScaled, kBounds, kEdge };
constexpr int kNumRandomKinds = 6;

class RandomHierarchy {
 public:
  explicit RandomHierarchy(unsigned seed) : rng_(seed) {}

  /// `max_inequalities` caps the inequality rows over all levels (the reference enumerates
  /// 3^rows patterns per level).
  DenseHierarchy make(RandomKind kind, int max_inequalities, bool regularise) {
    DenseHierarchy h;
    h.n = uniform_int(1, 5);
    const int num_levels = uniform_int(1, 4);
    int inequalities_left = max_inequalities;
    for (int k = 0; k < num_levels; ++k) {
      DenseLevel level;
      const bool empty = kind == RandomKind::kEdge && uniform() < 0.3;
      const int ne = empty ? 0 : uniform_int(0, std::min(3, h.n + 1));
      const int ni = empty ? 0 : uniform_int(0, std::min(inequalities_left, 3));
      inequalities_left -= ni;
      level.A = gaussian_matrix(ne, h.n);
      level.b = gaussian_matrix(ne, 1);
      if (kind == RandomKind::kRankDeficient && ne >= 2) {
        level.A.row(ne - 1) = uniform() * level.A.row(0) - uniform() * level.A.row(ne - 2);
        if (uniform() < 0.5) level.b(ne - 1) = uniform() * level.b(0);
      }
      if (kind == RandomKind::kRankDeficient && k > 0 && ne >= 1 && h.levels[k - 1].A.rows() > 0) {
        level.A.row(0) = 2.0 * h.levels[k - 1].A.row(0);  // a direction a higher level fixed
      }
      for (int i = 0; i < ni; ++i) level.rows.push_back(random_row(kind, h.n));
      if (kind == RandomKind::kBadlyScaled) {
        for (int i = 0; i < ne; ++i) {
          const double s = std::pow(10.0, uniform(-3.0, 3.0));
          level.A.row(i) *= s;
          level.b(i) *= s;
        }
      }
      h.levels.push_back(std::move(level));
    }
    if (regularise) {
      DenseLevel level;
      level.A = Eigen::MatrixXd::Identity(h.n, h.n) * uniform(0.01, 1.0);
      level.b = gaussian_matrix(h.n, 1) * (uniform() < 0.5 ? 0.0 : 1.0);
      h.levels.push_back(std::move(level));
    }
    return h;
  }

  double uniform(double lo = 0.0, double hi = 1.0) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  int uniform_int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  Eigen::MatrixXd gaussian_matrix(int rows, int cols) {
    std::normal_distribution<double> normal;
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) m(i, j) = normal(rng_);
    return m;
  }

 private:
  DenseRow random_row(RandomKind kind, int n) {
    DenseRow row;
    if (kind == RandomKind::kBounds || uniform() < 0.25) {
      row.c = Eigen::RowVectorXd::Zero(n);
      row.c(uniform_int(0, n - 1)) = uniform() < 0.7 ? 1.0 : uniform(-3.0, 3.0) + 0.1;
    } else {
      row.c = gaussian_matrix(1, n);
    }
    if (kind == RandomKind::kBadlyScaled) row.c *= std::pow(10.0, uniform(-3.0, 3.0));
    // Interval around a random value of the row; conflicting problems shift it away from zero.
    const double centre =
        (kind == RandomKind::kConflicting ? 3.0 : 1.0) * uniform(-1.5, 1.5) * row.c.norm();
    const double width = uniform() < 0.15 ? 0.0 : uniform(0.0, 1.0) * row.c.norm();
    row.lower = centre - 0.5 * width;
    row.upper = centre + 0.5 * width;
    const double one_sided = uniform();
    if (one_sided < 0.2)
      row.lower = -kInf;
    else if (one_sided < 0.4)
      row.upper = kInf;
    return row;
  }

  std::mt19937 rng_;
};

}  // namespace ahqp::solver::testing
