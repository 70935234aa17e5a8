// Plain loops over column-major storage for the solver's small dense products (internal).
// At the sizes of a control stack (n ≈ 10–30) Eigen's dynamic-size products spend more time
// choosing a kernel than computing; these loops vectorise on contiguous columns instead.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace ahqp::solver::detail {

/// The exponent field of a double: all ones is a NaN or ±Inf.
inline constexpr std::uint64_t kExponentBits = 0x7ff0000000000000ULL;

/// max(largest, the largest exponent field of n contiguous doubles): equal to kExponentBits when
/// one of them is a NaN or ±Inf. An integer maximum, which vectorises (a floating-point sum would
/// be one long dependency chain, and Eigen's allFinite() is slower on small strided blocks).
inline std::uint64_t largest_exponent(const double* data, long n, std::uint64_t largest) {
  for (long i = 0; i < n; ++i) {
    largest = std::max(largest, std::bit_cast<std::uint64_t>(data[i]) & kExponentBits);
  }
  return largest;
}

/// The same over a column-major block (one loop when it is contiguous).
template <typename Block>
std::uint64_t largest_exponent(const Block& block, std::uint64_t largest) {
  const auto rows = static_cast<long>(block.rows());
  const auto cols = static_cast<long>(block.cols());
  const auto stride = static_cast<long>(block.outerStride());
  if (rows == stride || cols == 1) return largest_exponent(block.data(), rows * cols, largest);
  for (long j = 0; j < cols; ++j)
    largest = largest_exponent(block.data() + j * stride, rows, largest);
  return largest;
}

/// Σ a[i]·b[i] over n contiguous entries. A plain loop cannot be vectorised without
/// reassociating the sum (which the compiler may not do for doubles). With AVX-512: two
/// accumulators over blocks of 8 and one masked block for the tail (masked-out lanes are not
/// read), so a dot of 13 entries is two loads and one reduction; Eigen's packet reduction, which
/// finishes the tail one scalar at a time, otherwise.
inline double dot(const double* a, const double* b, int n) {
#if defined(__AVX512F__)
  __m512d acc0 = _mm512_setzero_pd();
  __m512d acc1 = _mm512_setzero_pd();
  int i = 0;
  for (; i + 16 <= n; i += 16) {
    acc0 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i), _mm512_loadu_pd(b + i), acc0);
    acc1 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i + 8), _mm512_loadu_pd(b + i + 8), acc1);
  }
  if (i + 8 <= n) {
    acc0 = _mm512_fmadd_pd(_mm512_loadu_pd(a + i), _mm512_loadu_pd(b + i), acc0);
    i += 8;
  }
  if (i < n) {
    const auto mask = static_cast<__mmask8>((1u << (n - i)) - 1u);
    acc1 = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(mask, a + i), _mm512_maskz_loadu_pd(mask, b + i),
                           acc1);
  }
  // The reduction of GCC's _mm512_reduce_add_pd, in its order (upper half + lower half of 8, then
  // of 4, then of 2), written on the vector's lanes: GCC 12's intrinsics for it start from
  // _mm256_undefined_pd(), which -Wuninitialized reports wherever the dot is inlined.
  const __m512d s = _mm512_add_pd(acc0, acc1);
  const double t0 = s[4] + s[0], t1 = s[5] + s[1], t2 = s[6] + s[2], t3 = s[7] + s[3];
  return (t2 + t0) + (t3 + t1);
#else
  if (n <= 0) return 0.0;
  return Eigen::Map<const Eigen::VectorXd>(a, n).dot(Eigen::Map<const Eigen::VectorXd>(b, n));
#endif
}

/// Σ a[i·stride]·b[i]: a row of a column-major matrix against a contiguous vector.
inline double dot_strided(const double* a, long stride, const double* b, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i * stride] * b[i];
  return s;
}

/// y[0:m] += alpha · A x, A m × c column-major with leading dimension lda.
inline void gemv_add(int m, int c, double alpha, const double* A, long lda, const double* x,
                     double* y) {
  for (int j = 0; j < c; ++j) {
    const double s = alpha * x[j];
    const double* col = A + j * lda;
    for (int i = 0; i < m; ++i) y[i] += s * col[i];
  }
}

/// y[0:c] = Aᵀ x, A m × c column-major with leading dimension lda.
inline void gemv_transposed(int m, int c, const double* A, long lda, const double* x, double* y) {
  for (int j = 0; j < c; ++j) y[j] = dot(A + j * lda, x, m);
}

/// out_k[j·out_stride] = rows[k] · B[:, j] for k < 4 and the c columns of B (n × c, ldb,
/// column-major): four rows against one pass over B (each column of B is loaded once for all
/// four, which halves the loads per multiply-add of four separate projections).
inline void project_rows4(const double* const rows[4], int n, const double* B, long ldb, int c,
                          double* const out[4], long out_stride) {
#if defined(__AVX512F__)
  const double* r0 = rows[0];
  const double* r1 = rows[1];
  const double* r2 = rows[2];
  const double* r3 = rows[3];
  const int full = n & ~7;
  const auto mask = static_cast<__mmask8>((1u << (n - full)) - 1u);
  auto sum = [](__m512d s) {
    const double t0 = s[4] + s[0], t1 = s[5] + s[1], t2 = s[6] + s[2], t3 = s[7] + s[3];
    return (t2 + t0) + (t3 + t1);
  };
  for (int j = 0; j < c; ++j) {
    const double* b = B + j * ldb;
    __m512d a0 = _mm512_setzero_pd();
    __m512d a1 = _mm512_setzero_pd();
    __m512d a2 = _mm512_setzero_pd();
    __m512d a3 = _mm512_setzero_pd();
    for (int i = 0; i < full; i += 8) {
      const __m512d v = _mm512_loadu_pd(b + i);
      a0 = _mm512_fmadd_pd(_mm512_loadu_pd(r0 + i), v, a0);
      a1 = _mm512_fmadd_pd(_mm512_loadu_pd(r1 + i), v, a1);
      a2 = _mm512_fmadd_pd(_mm512_loadu_pd(r2 + i), v, a2);
      a3 = _mm512_fmadd_pd(_mm512_loadu_pd(r3 + i), v, a3);
    }
    if (full < n) {
      const __m512d v = _mm512_maskz_loadu_pd(mask, b + full);
      a0 = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(mask, r0 + full), v, a0);
      a1 = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(mask, r1 + full), v, a1);
      a2 = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(mask, r2 + full), v, a2);
      a3 = _mm512_fmadd_pd(_mm512_maskz_loadu_pd(mask, r3 + full), v, a3);
    }
    out[0][j * out_stride] = sum(a0);
    out[1][j * out_stride] = sum(a1);
    out[2][j * out_stride] = sum(a2);
    out[3][j * out_stride] = sum(a3);
  }
#else
  for (int k = 0; k < 4; ++k) {
    for (int j = 0; j < c; ++j) out[k][j * out_stride] = dot(rows[k], B + j * ldb, n);
  }
#endif
}

/// out[j·out_stride] = row · B[:, j] for the c columns of B (n × c, ldb, column-major).
inline void project_row(const double* row, int n, const double* B, long ldb, int c, double* out,
                        long out_stride) {
  for (int j = 0; j < c; ++j) out[j * out_stride] = dot(row, B + j * ldb, n);
}

/// x ← (I − τ v vᵀ) x with v = [1; essential], x of length len (contiguous).
inline void reflect(const double* essential, double tau, double* x, int len) {
  if (tau == 0.0) return;
  const double s = tau * (x[0] + dot(essential, x + 1, len - 1));
  x[0] -= s;
  for (int i = 1; i < len; ++i) x[i] -= s * essential[i - 1];
}

/// Cholesky factorisation G = L Lᵀ in place (the lower triangle of the n × n column-major G, ld),
/// left-looking: each column takes one axpy per column before it. False as soon as a pivot is not
/// positive (G is then not positive definite to working precision; G is left part-factorised).
/// Plain loops, four earlier columns a pass: at n ≈ 60 Eigen's LLT spends more time in its
/// per-column block expressions than in the n³/3 flops.
inline bool cholesky_lower(double* G, long ld, int n) {
  for (int j = 0; j < n; ++j) {
    double* cj = G + j * ld;
    int k = 0;
    for (; k + 4 <= j; k += 4) {  // four columns a pass: one load and store of column j for four
      const double* c0 = G + k * ld;
      const double* c1 = c0 + ld;
      const double* c2 = c1 + ld;
      const double* c3 = c2 + ld;
      const double l0 = c0[j], l1 = c1[j], l2 = c2[j], l3 = c3[j];
      for (int i = j; i < n; ++i) cj[i] -= l0 * c0[i] + l1 * c1[i] + l2 * c2[i] + l3 * c3[i];
    }
    for (; k < j; ++k) {
      const double* ck = G + k * ld;
      const double ljk = ck[j];
      for (int i = j; i < n; ++i) cj[i] -= ljk * ck[i];
    }
    const double pivot = cj[j];
    if (!(pivot > 0.0)) return false;
    const double d = std::sqrt(pivot);
    cj[j] = d;
    const double inverse = 1.0 / d;
    for (int i = j + 1; i < n; ++i) cj[i] *= inverse;
  }
  return true;
}

/// cholesky_lower by panels of 16 columns (left-looking): each panel first takes the columns
/// before it in one matrix product (Eigen's blocked kernel), then is factorised by the plain loops.
/// From n = 48 on; the plain loops below that.
inline bool cholesky_lower_blocked(double* G, long ld, int n) {
  constexpr int kPanel = 16;
  if (n < 3 * kPanel) return cholesky_lower(G, ld, n);
  Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> A(G, n, n, Eigen::OuterStride<>(ld));
  for (int j = 0; j < n; j += kPanel) {
    const int b = std::min(kPanel, n - j);
    const int m = n - j;
    if (j > 0) {
      A.block(j, j, m, b).noalias() -= A.block(j, 0, m, j) * A.block(j, 0, b, j).transpose();
    }
    double* panel = G + j + j * ld;
    if (!cholesky_lower(panel, ld, b)) return false;  // the diagonal block
    // The rows below it: L21 = A21 L11⁻ᵀ, column by column.
    for (int c = 0; c < b; ++c) {
      double* pc = panel + c * ld;
      for (int k = 0; k < c; ++k) {
        const double* pk = panel + k * ld;
        const double l = pk[c];
        for (int i = b; i < m; ++i) pc[i] -= l * pk[i];
      }
      const double inverse = 1.0 / pc[c];
      for (int i = b; i < m; ++i) pc[i] *= inverse;
    }
  }
  return true;
}

/// Solves U u = rhs in place, U the leading r × r upper triangle of column-major storage.
inline void solve_upper(const double* U, long ldu, int r, double* u) {
  for (int j = r - 1; j >= 0; --j) {
    const double* col = U + j * ldu;
    u[j] /= col[j];
    const double s = u[j];
    for (int i = 0; i < j; ++i) u[i] -= s * col[i];
  }
}

/// Solves Uᵀ u = rhs in place (forward substitution), U as in solve_upper.
inline void solve_upper_transposed(const double* U, long ldu, int r, double* u) {
  for (int j = 0; j < r; ++j) {
    const double* col = U + j * ldu;
    u[j] = (u[j] - dot(col, u, j)) / col[j];
  }
}

}  // namespace ahqp::solver::detail
