#include "householder_qr.hpp"

#include <algorithm>
#include <utility>

namespace ahqp::solver::detail {

int pivoted_qr(MatrixRef a, double* tau, int* perm, double* column_weight, double tolerance,
               double* work) {
  const int m = static_cast<int>(a.rows());
  const int c = static_cast<int>(a.cols());
  // work[0, c): remaining column norms (downdated), work[c, 2c): norms at the last recompute,
  // work[2c, ...): scratch for the reflectors.
  double* norms = work;
  double* reference = work + c;
  double* scratch = work + 2 * c;
  for (int j = 0; j < c; ++j) {
    perm[j] = j;
    norms[j] = reference[j] = a.col(j).norm();
  }
  const int steps = std::min(m, c);
  int rank = 0;
  for (int i = 0; i < steps; ++i) {
    int best = -1;
    double best_norm = tolerance;
    for (int j = i; j < c; ++j) {
      const double weighted = norms[j] * column_weight[j];
      if (weighted > best_norm) {
        best_norm = weighted;
        best = j;
      }
    }
    if (best < 0) break;
    if (best != i) {
      a.col(i).swap(a.col(best));
      std::swap(perm[i], perm[best]);
      std::swap(column_weight[i], column_weight[best]);
      std::swap(norms[i], norms[best]);
      std::swap(reference[i], reference[best]);
    }
    double beta = 0.0;
    a.col(i).segment(i, m - i).makeHouseholderInPlace(tau[i], beta);
    a(i, i) = beta;
    if (i + 1 < c) {
      a.block(i, i + 1, m - i, c - i - 1)
          .applyHouseholderOnTheLeft(a.col(i).segment(i + 1, m - i - 1), tau[i], scratch);
    }
    // Downdate the remaining norms; recompute one when cancellation has eaten its digits.
    for (int j = i + 1; j < c; ++j) {
      if (norms[j] == 0.0) continue;
      const double ratio = std::abs(a(i, j)) / norms[j];
      const double left = std::max(0.0, (1.0 - ratio) * (1.0 + ratio));
      const double estimate = norms[j] / reference[j];
      if (left * estimate * estimate <= 1e-8) {
        norms[j] = reference[j] = a.col(j).segment(i + 1, m - i - 1).norm();
      } else {
        norms[j] *= std::sqrt(left);
      }
    }
    rank = i + 1;
  }
  return rank;
}

void apply_qt(const Eigen::MatrixXd& storage, int m, int rank, const double* tau, VectorRef v,
              double* work) {
  for (int i = 0; i < rank; ++i) {
    v.segment(i, m - i).applyHouseholderOnTheLeft(storage.col(i).segment(i + 1, m - i - 1), tau[i],
                                                  work);
  }
}

void apply_q_right(const Eigen::MatrixXd& storage, int m, int rank, const double* tau, MatrixRef z,
                   double* work) {
  for (int i = 0; i < rank; ++i) {
    z.middleCols(i, m - i).applyHouseholderOnTheRight(storage.col(i).segment(i + 1, m - i - 1),
                                                      tau[i], work);
  }
}

}  // namespace ahqp::solver::detail
