// Householder QR factorisations on preallocated blocks (internal to the solver). Nothing here
// allocates: every scratch vector is passed in.
#pragma once

#include <Eigen/Core>
#include <Eigen/Householder>

namespace ahqp::solver::detail {

using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;
using VectorRef = Eigen::Ref<Eigen::VectorXd>;

/// Turns x (len entries) into a Householder vector in place: (I − τ v vᵀ) x = β e₁ with
/// v = [1; x[1:]] on exit; returns β (x[0] itself is left for the caller to overwrite).
double make_reflector(double* x, int len, double& tau);

/// Z ← Z (I − τ v vᵀ), v = [1; essential], Z rows × cols column-major with leading dimension ldz.
/// `work` needs `rows` entries.
void reflect_right(double* z, long ldz, int rows, int cols, const double* essential, double tau,
                   double* work);

/// Column-pivoted Householder QR of the m×c block `a`, in place: A P = Q R.
/// The pivot is the column of largest remaining norm times `column_weight[j]` (so rows of very
/// different scale compete fairly); the factorisation stops when that weighted norm is at most
/// `tolerance`, and the number of reflectors made (the numerical rank) is returned.
/// On exit the first `rank` rows of a hold R (upper triangle), the entries below the diagonal the
/// essential parts of the reflectors, `tau` their coefficients, and `perm[j]` the original index
/// of the column now at j (columns and weights are swapped physically). `work` needs 2c + max(m, c)
/// entries.
int pivoted_qr(MatrixRef a, double* tau, int* perm, double* column_weight, double tolerance,
               double* work);

/// v ← Qᵀ v for the first `rank` reflectors stored in `a` (as left by pivoted_qr).
void apply_qt(const Eigen::MatrixXd& storage, int m, int rank, const double* tau, VectorRef v,
              double* work);

/// Z ← Z Q (Z has m columns), for the first `rank` reflectors stored in `storage`.
void apply_q_right(const Eigen::MatrixXd& storage, int m, int rank, const double* tau, MatrixRef z,
                   double* work);

}  // namespace ahqp::solver::detail
