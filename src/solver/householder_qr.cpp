#include "householder_qr.hpp"

#include <algorithm>
#include <utility>

namespace ahqp::solver::detail {

int pivoted_qr(MatrixRef a, double* tau, int* perm, double* column_weight, double tolerance,
               double* work) {
  const int m = static_cast<int>(a.rows());
  const int c = static_cast<int>(a.cols());
  for (int j = 0; j < c; ++j) perm[j] = j;
  const int steps = std::min(m, c);
  int rank = 0;
  for (int i = 0; i < steps; ++i) {
    int best = -1;
    double best_norm = tolerance;
    for (int j = i; j < c; ++j) {
      const double weighted = a.col(j).segment(i, m - i).norm() * column_weight[j];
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
    }
    double beta = 0.0;
    a.col(i).segment(i, m - i).makeHouseholderInPlace(tau[i], beta);
    a(i, i) = beta;
    if (i + 1 < c) {
      a.block(i, i + 1, m - i, c - i - 1)
          .applyHouseholderOnTheLeft(a.col(i).segment(i + 1, m - i - 1), tau[i], work);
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
