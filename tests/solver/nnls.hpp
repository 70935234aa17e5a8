// Lawson–Hanson non-negative least squares (test helper): min ‖G λ − h‖ subject to λ ≥ 0.
#pragma once

#include <Eigen/Dense>

#include <vector>

namespace ahqp::solver::testing {

inline Eigen::VectorXd nnls(const Eigen::MatrixXd& G, const Eigen::VectorXd& h) {
  const int m = static_cast<int>(G.cols());
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m);
  std::vector<bool> passive(static_cast<std::size_t>(m), false);
  for (int outer = 0; outer < 3 * m + 10; ++outer) {
    const Eigen::VectorXd w = G.transpose() * (h - G * lambda);
    int best = -1;
    double best_w = 1e-12 * (1.0 + G.norm() * h.norm());
    for (int j = 0; j < m; ++j) {
      if (!passive[j] && w(j) > best_w) {
        best_w = w(j);
        best = j;
      }
    }
    if (best < 0) break;
    passive[best] = true;
    for (int inner = 0; inner < 3 * m + 10; ++inner) {
      std::vector<int> index;
      for (int j = 0; j < m; ++j)
        if (passive[j]) index.push_back(j);
      Eigen::MatrixXd Gp(G.rows(), static_cast<int>(index.size()));
      for (std::size_t j = 0; j < index.size(); ++j) Gp.col(static_cast<int>(j)) = G.col(index[j]);
      const Eigen::VectorXd s = Gp.completeOrthogonalDecomposition().solve(h);
      if (s.minCoeff() > 0.0) {
        lambda.setZero();
        for (std::size_t j = 0; j < index.size(); ++j) lambda(index[j]) = s(static_cast<int>(j));
        break;
      }
      double alpha = 1.0;
      for (std::size_t j = 0; j < index.size(); ++j) {
        const double sj = s(static_cast<int>(j));
        if (sj <= 0.0) alpha = std::min(alpha, lambda(index[j]) / (lambda(index[j]) - sj));
      }
      for (std::size_t j = 0; j < index.size(); ++j) {
        lambda(index[j]) += alpha * (s(static_cast<int>(j)) - lambda(index[j]));
        if (lambda(index[j]) <= 1e-15) {
          lambda(index[j]) = 0.0;
          passive[index[j]] = false;
        }
      }
    }
  }
  return lambda;
}

}  // namespace ahqp::solver::testing
