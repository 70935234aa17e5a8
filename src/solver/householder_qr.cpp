#include "householder_qr.hpp"

#include "dense_kernels.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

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

#if defined(__AVX512F__)
namespace {
// reflect_right with w = Z v held in NV registers of 8 doubles (rows ≤ 8·NV, the last register
// masked): one load per entry of Z in the first pass and one load and store in the second,
// instead of also loading and storing w at every column. The same fused multiply-adds in the
// same order as the loops below, so bit for bit the same result.
template <int NV>
void reflect_right_registers(double* z, long ldz, int rows, int cols, const double* essential,
                             double tau) {
  const int tail = rows - 8 * (NV - 1);
  const auto mask = static_cast<__mmask8>(tail >= 8 ? 0xFFu : (1u << tail) - 1u);
  __m512d w[NV];
#pragma GCC unroll 16
  for (int v = 0; v < NV - 1; ++v) w[v] = _mm512_loadu_pd(z + 8 * v);
  w[NV - 1] = _mm512_maskz_loadu_pd(mask, z + 8 * (NV - 1));
  for (int l = 0; l + 1 < cols; ++l) {
    const double s = essential[l];
    if (s == 0.0) continue;
    const __m512d sv = _mm512_set1_pd(s);
    const double* col = z + (l + 1) * ldz;
#pragma GCC unroll 16
    for (int v = 0; v < NV - 1; ++v) w[v] = _mm512_fmadd_pd(sv, _mm512_loadu_pd(col + 8 * v), w[v]);
    w[NV - 1] = _mm512_fmadd_pd(sv, _mm512_maskz_loadu_pd(mask, col + 8 * (NV - 1)), w[NV - 1]);
  }
  // col ← col − a·w.
  auto subtract = [&](double* col, __m512d a) {
#pragma GCC unroll 16
    for (int v = 0; v < NV - 1; ++v) {
      _mm512_storeu_pd(col + 8 * v, _mm512_fnmadd_pd(a, w[v], _mm512_loadu_pd(col + 8 * v)));
    }
    _mm512_mask_storeu_pd(
        col + 8 * (NV - 1), mask,
        _mm512_fnmadd_pd(a, w[NV - 1], _mm512_maskz_loadu_pd(mask, col + 8 * (NV - 1))));
  };
  subtract(z, _mm512_set1_pd(tau));
  for (int l = 0; l + 1 < cols; ++l) {
    if (essential[l] != 0.0) subtract(z + (l + 1) * ldz, _mm512_set1_pd(tau * essential[l]));
  }
}
}  // namespace
#endif

void reflect_right(double* z, long ldz, int rows, int cols, const double* essential, double tau,
                   double* work) {
  if (tau == 0.0) return;
#if defined(__AVX512F__)
  switch ((rows + 7) / 8) {
    case 1:
      return reflect_right_registers<1>(z, ldz, rows, cols, essential, tau);
    case 2:
      return reflect_right_registers<2>(z, ldz, rows, cols, essential, tau);
    case 3:
      return reflect_right_registers<3>(z, ldz, rows, cols, essential, tau);
    case 4:
      return reflect_right_registers<4>(z, ldz, rows, cols, essential, tau);
    case 5:
      return reflect_right_registers<5>(z, ldz, rows, cols, essential, tau);
    case 6:
      return reflect_right_registers<6>(z, ldz, rows, cols, essential, tau);
    case 7:
      return reflect_right_registers<7>(z, ldz, rows, cols, essential, tau);
    case 8:
      return reflect_right_registers<8>(z, ldz, rows, cols, essential, tau);
    case 9:
      return reflect_right_registers<9>(z, ldz, rows, cols, essential, tau);
    case 10:
      return reflect_right_registers<10>(z, ldz, rows, cols, essential, tau);
    case 11:
      return reflect_right_registers<11>(z, ldz, rows, cols, essential, tau);
    case 12:
      return reflect_right_registers<12>(z, ldz, rows, cols, essential, tau);
    case 13:
      return reflect_right_registers<13>(z, ldz, rows, cols, essential, tau);
    case 14:
      return reflect_right_registers<14>(z, ldz, rows, cols, essential, tau);
    case 15:
      return reflect_right_registers<15>(z, ldz, rows, cols, essential, tau);
    case 16:
      return reflect_right_registers<16>(z, ldz, rows, cols, essential, tau);
    default:
      break;  // more rows (or none): the loops below
  }
#endif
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
