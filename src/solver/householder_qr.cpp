#include "householder_qr.hpp"

#include "dense_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace ahqp::solver::detail {

double make_reflector(double* x, int len, double& tau) {
  const double c0 = x[0];
  const double tail = len > 1 ? dot(x + 1, x + 1, len - 1) : 0.0;
  if (tail <= std::numeric_limits<double>::min()) {
    tau = 0.0;
    for (int i = 1; i < len; ++i) x[i] = 0.0;
    return c0;
  }
  double beta = std::sqrt(c0 * c0 + tail);
  if (c0 >= 0.0) beta = -beta;
  const double scale = 1.0 / (c0 - beta);
  for (int i = 1; i < len; ++i) x[i] *= scale;
  tau = (beta - c0) / beta;
  return beta;
}

int pivoted_qr(MatrixRef a, double* tau, int* perm, double* column_weight, double tolerance,
               double* work) {
  const int m = static_cast<int>(a.rows());
  const int c = static_cast<int>(a.cols());
  const long ld = a.outerStride();
  double* A = a.data();
  // work[0, c): remaining squared column norms (downdated), work[c, 2c): the same at the last
  // recompute. Squares spare a square root and two divisions per column and step; the pivot
  // test norm·weight > tolerance is compared squared (all three are non-negative).
  double* norms = work;
  double* reference = work + c;
  for (int j = 0; j < c; ++j) {
    perm[j] = j;
    norms[j] = reference[j] = dot(A + j * ld, A + j * ld, m);
  }
  const int steps = std::min(m, c);
  const double tolerance2 = tolerance * tolerance;
  int rank = 0;
  for (int i = 0; i < steps; ++i) {
    int best = -1;
    double best_norm = tolerance2;
    for (int j = i; j < c; ++j) {
      const double weighted = norms[j] * (column_weight[j] * column_weight[j]);
      if (weighted > best_norm) {
        best_norm = weighted;
        best = j;
      }
    }
    if (best < 0) break;
    if (best != i) {
      std::swap_ranges(A + i * ld, A + i * ld + m, A + best * ld);
      std::swap(perm[i], perm[best]);
      std::swap(column_weight[i], column_weight[best]);
      std::swap(norms[i], norms[best]);
      std::swap(reference[i], reference[best]);
    }
    double* head = A + i * ld + i;
    head[0] = make_reflector(head, m - i, tau[i]);
    for (int j = i + 1; j < c; ++j) reflect(head + 1, tau[i], A + j * ld + i, m - i);
    // Downdate the remaining norms; recompute one when cancellation has eaten its digits (what
    // is left is at most 1e-8 of its square at the last recompute, as LAPACK's xGEQP3).
    for (int j = i + 1; j < c; ++j) {
      if (norms[j] == 0.0) continue;
      const double* col = A + j * ld;
      const double left = norms[j] - col[i] * col[i];
      if (left <= 1e-8 * reference[j]) {
        norms[j] = reference[j] = dot(col + i + 1, col + i + 1, m - i - 1);
      } else {
        norms[j] = left;
      }
    }
    rank = i + 1;
  }
  return rank;
}

void apply_qt(const Eigen::MatrixXd& storage, int m, int rank, const double* tau, VectorRef v,
              double* /*work*/) {
  const long ld = storage.outerStride();
  for (int i = 0; i < rank; ++i)
    reflect(storage.data() + i * ld + i + 1, tau[i], v.data() + i, m - i);
}

void reflect_right(double* z, long ldz, int rows, int cols, const double* essential, double tau,
                   double* work) {
  if (tau == 0.0) return;
  // w = Z v, then Z -= τ w vᵀ. Columns whose entry of v is exactly zero are skipped: a bound row
  // projected on a basis that is still a signed permutation (the first levels) gives a reflector
  // with one non-zero, which then swaps two columns in O(rows) instead of O(rows·cols).
  for (int r = 0; r < rows; ++r) work[r] = z[r];
  for (int l = 0; l + 1 < cols; ++l) {
    const double s = essential[l];
    if (s == 0.0) continue;
    const double* col = z + (l + 1) * ldz;
    for (int r = 0; r < rows; ++r) work[r] += s * col[r];
  }
  for (int r = 0; r < rows; ++r) z[r] -= tau * work[r];
  for (int l = 0; l + 1 < cols; ++l) {
    if (essential[l] == 0.0) continue;
    const double s = tau * essential[l];
    double* col = z + (l + 1) * ldz;
    for (int r = 0; r < rows; ++r) col[r] -= s * work[r];
  }
}

void apply_q_right(const Eigen::MatrixXd& storage, int m, int rank, const double* tau, MatrixRef z,
                   double* work) {
  const long ld = storage.outerStride();
  const long ldz = z.outerStride();
  const int rows = static_cast<int>(z.rows());
  for (int i = 0; i < rank; ++i) {
    reflect_right(z.data() + i * ldz, ldz, rows, m - i, storage.data() + i * ld + i + 1, tau[i],
                  work);
  }
}

}  // namespace ahqp::solver::detail
