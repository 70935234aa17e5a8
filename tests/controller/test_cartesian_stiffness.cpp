// The joint-stiffness fit: an exactly realisable Cartesian stiffness is reproduced, a
// non-realisable one reports its residual.
#include "panda_fixture.hpp"

#include <ahqp/controller/cartesian_stiffness.hpp>

#include <gtest/gtest.h>

#include <random>

namespace ahqp::controller {
namespace {

Eigen::MatrixXd panda_jacobian(const Eigen::VectorXd& q) {
  robot::RobotData data(testing::panda());
  robot::update(testing::panda(), data, q, Eigen::VectorXd::Zero(7));
  Eigen::MatrixXd J(6, 7);
  robot::frame_jacobian(testing::panda(), data, testing::panda().tool_frame(), J);
  return J;
}

TEST(CartesianStiffness, ReproducesAStiffnessBuiltFromADiagonalJointStiffness) {
  std::mt19937 rng(50);
  std::uniform_real_distribution<double> gain(50.0, 1000.0);
  Eigen::VectorXd q = testing::panda().home();
  for (int trial = 0; trial < 5; ++trial) {
    q(trial) += 0.3;
    const Eigen::MatrixXd J = panda_jacobian(q);
    Eigen::VectorXd K(7);
    for (int i = 0; i < 7; ++i) K(i) = gain(rng);
    // K_x = (J K⁻¹ Jᵀ)⁻¹: the Cartesian stiffness this joint stiffness realises.
    const Eigen::MatrixXd C = J * K.cwiseInverse().asDiagonal() * J.transpose();
    const Eigen::MatrixXd K_x = C.inverse();
    const JointStiffnessFit fit = fit_joint_stiffness(J, K_x);
    EXPECT_LT(fit.relative_residual, 1e-8);
    EXPECT_LT((fit.K_qp - K).cwiseAbs().maxCoeff() / K.maxCoeff(), 1e-6) << "trial " << trial;
  }
}

TEST(CartesianStiffness, ReportsTheResidualOfANonRealisableStiffness) {
  const Eigen::MatrixXd J = panda_jacobian(testing::panda().home());
  // Isotropic 1000 N/m, 100 N·m/rad: no diagonal joint stiffness gives it at this pose.
  Eigen::MatrixXd K_x = Eigen::MatrixXd::Identity(6, 6) * 1000.0;
  K_x.bottomRightCorner(3, 3) *= 0.1;
  const JointStiffnessFit fit = fit_joint_stiffness(J, K_x);
  EXPECT_GT(fit.relative_residual, 1e-3);
  EXPECT_TRUE((fit.K_qp.array() >= 0.0).all());
  // The residual is the one of the returned stiffness, recomputed here.
  const Eigen::MatrixXd C = J * fit.K_qp.cwiseInverse().asDiagonal() * J.transpose();
  EXPECT_NEAR((C - K_x.inverse()).norm(), fit.residual, 1e-12);
  // And no single-joint change improves it (a local optimality check of the fit); joints clamped
  // at K_max (compliance 0 at the optimum) are left out.
  for (int i = 0; i < 7; ++i) {
    if (fit.K_qp(i) >= 1e5) continue;
    for (double factor : {0.9, 1.1}) {
      Eigen::VectorXd K = fit.K_qp;
      K(i) *= factor;
      const Eigen::MatrixXd C_i = J * K.cwiseInverse().asDiagonal() * J.transpose();
      EXPECT_GE((C_i - K_x.inverse()).norm(), fit.residual * (1 - 1e-9));
    }
  }
}

}  // namespace
}  // namespace ahqp::controller
