// The joint-gain fit of a Cartesian stiffness: an exactly realisable K_x is reproduced; the
// gains stay inside the bounds or the fit says it failed and by how much; along a motion it does
// better on that motion than a fit at one pose; the realised Cartesian stiffness J⁺ᵀ K_qp J⁺
// (computed here with the stiffness-weighted pseudo-inverse) matches K_x within the reported
// residual; K_qd follows the damping ratio with the joint-space inertia.
#include "panda_fixture.hpp"

#include <ahqp/controller/cartesian_stiffness.hpp>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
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

// The Cartesian stiffness a diagonal joint stiffness K realises at J: J⁺ᵀ K J⁺ with
// J⁺ = K⁻¹ Jᵀ (J K⁻¹ Jᵀ)⁻¹ (the stiffness-weighted pseudo-inverse of the redundant arm).
Eigen::MatrixXd realised_stiffness(const Eigen::MatrixXd& J, const Eigen::VectorXd& K) {
  const Eigen::MatrixXd Kinv = K.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd J_plus = Kinv * J.transpose() * (J * Kinv * J.transpose()).inverse();
  return J_plus.transpose() * K.asDiagonal() * J_plus;
}

// ‖K_x^½ K_r⁻¹ K_x^½ − I‖_F / √r, from the realised stiffness.
double relative_mismatch(const Eigen::MatrixXd& K_r, const Eigen::MatrixXd& K_x) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> e(K_x);
  const Eigen::MatrixXd W =
      e.eigenvectors() * e.eigenvalues().cwiseSqrt().asDiagonal() * e.eigenvectors().transpose();
  const int r = static_cast<int>(K_x.rows());
  return (W * K_r.inverse() * W - Eigen::MatrixXd::Identity(r, r)).norm() / std::sqrt(r);
}

// The eigenvalues of K_x^-½ K_r K_x^-½ (1 each when K_r = K_x).
Eigen::VectorXd stiffness_ratios(const Eigen::MatrixXd& K_r, const Eigen::MatrixXd& K_x) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> e(K_x);
  const Eigen::MatrixXd W_inv = e.eigenvectors() *
                                e.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() *
                                e.eigenvectors().transpose();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(W_inv * K_r * W_inv).eigenvalues();
}

Eigen::MatrixXd diagonal(std::initializer_list<double> k) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(k.size()));
  int i = 0;
  for (double x : k) v(i++) = x;
  return v.asDiagonal();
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
    EXPECT_TRUE(fit.ok) << fit.message;
    EXPECT_LT(fit.relative_residual, 1e-8);
    EXPECT_LT((fit.K_qp - K).cwiseAbs().maxCoeff() / K.maxCoeff(), 1e-6) << "trial " << trial;
    // The realised stiffness, computed independently, is K_x.
    EXPECT_LT(relative_mismatch(realised_stiffness(J, fit.K_qp), K_x), 1e-7);
  }
}

// The case: 2000 N/m and 150 N·m/rad at home. Every gain stays inside the
// configuration's bounds (main returned the 1e5 cap on joints 1 and 4), and what is realised is
// what the fit reports: the realised stiffness J⁺ᵀ K_qp J⁺ against K_x.
TEST(CartesianStiffness, GainsStayInTheBoundsAndTheRealisedStiffnessIsReported) {
  const Eigen::MatrixXd J = panda_jacobian(testing::panda().home());
  const Eigen::MatrixXd K_x = diagonal({2000, 2000, 2000, 150, 150, 150});
  JointStiffnessFitSettings settings;
  settings.K_default = testing::panda().description().stiffness;
  settings.max_relative_residual = 1.0;  // see what it gives
  const JointStiffnessFit fit = fit_joint_stiffness(J, K_x, settings);
  for (int i = 0; i < 7; ++i) {
    EXPECT_GT(fit.K_qp(i), 0.0) << "joint " << i + 1;
    EXPECT_LE(fit.K_qp(i), kFitJointStiffnessMax) << "joint " << i + 1;
  }
  const Eigen::MatrixXd K_r = realised_stiffness(J, fit.K_qp);
  const double mismatch = relative_mismatch(K_r, K_x);
  EXPECT_NEAR(mismatch, fit.relative_residual, 1e-9);
  // ‖E‖₂ ≤ ‖E‖_F = √r ρ: each direction's stiffness ratio within [1/(1+√r ρ), 1/(1−√r ρ)].
  const double rho = std::sqrt(6.0) * fit.relative_residual;
  const Eigen::VectorXd ratios = stiffness_ratios(K_r, K_x);
  EXPECT_GE(ratios.minCoeff(), 1.0 / (1.0 + rho) - 1e-9);
  if (rho < 1.0) EXPECT_LE(ratios.maxCoeff(), 1.0 / (1.0 - rho) + 1e-9);
  // The residual is the best within the bounds: no single-joint change inside them improves it.
  for (int i = 0; i < 7; ++i) {
    for (double factor : {0.95, 1.05}) {
      Eigen::VectorXd K = fit.K_qp;
      K(i) = std::min(K(i) * factor, kFitJointStiffnessMax);
      if (K(i) == fit.K_qp(i)) continue;
      EXPECT_GE(relative_mismatch(realised_stiffness(J, K), K_x),
                fit.relative_residual * (1 - 1e-9))
          << "joint " << i + 1 << " x" << factor;
    }
  }
  std::printf("K_qp [%g %g %g %g %g %g %g], relative residual %.4f\n", fit.K_qp(0), fit.K_qp(1),
              fit.K_qp(2), fit.K_qp(3), fit.K_qp(4), fit.K_qp(5), fit.K_qp(6),
              fit.relative_residual);
}

TEST(CartesianStiffness, AnUnrealisableStiffnessIsAnErrorNamingTheResidual) {
  const Eigen::MatrixXd J = panda_jacobian(testing::panda().home());
  // Isotropic 3000 N/m and 300 N·m/rad: far stiffer than K_qp ≤ 3000 N·m/rad can make it.
  const JointStiffnessFit fit = fit_joint_stiffness(J, diagonal({3000, 3000, 3000, 300, 300, 300}));
  EXPECT_FALSE(fit.ok);
  EXPECT_GT(fit.relative_residual, 0.1);
  EXPECT_NE(fit.message.find("relative residual"), std::string::npos) << fit.message;
  EXPECT_NE(fit.message.find("upper bound K_max"), std::string::npos) << fit.message;
  for (int i = 0; i < 7; ++i) EXPECT_LE(fit.K_qp(i), kFitJointStiffnessMax);
  EXPECT_FALSE(fit.at_upper_bound.empty());
}

// Along a motion: fitted on five poses of a reach, the worst mismatch over those poses is no
// larger than that of the fit at the first pose alone, evaluated on the same poses; each pose's
// reported residual is the realised stiffness's.
TEST(CartesianStiffness, AlongAMotionDoesBetterOnThatMotionThanAtOnePose) {
  const robot::RobotModel& panda = testing::panda();
  std::vector<Eigen::VectorXd> poses;
  for (int p = 0; p < 5; ++p) {
    Eigen::VectorXd q = panda.home();
    q(0) += 0.15 * p;
    q(1) += 0.08 * p;
    q(3) += 0.12 * p;
    q(5) -= 0.05 * p;
    poses.push_back(q);
  }
  const Eigen::MatrixXd K_x = diagonal({1000, 1500, 1000, 100, 100, 100});
  JointStiffnessFitSettings settings;
  settings.K_default = panda.description().stiffness;
  settings.max_relative_residual = 1.0;
  const JointStiffnessFit along = fit_joint_gains(panda, poses, K_x, settings);
  const JointStiffnessFit home = fit_joint_gains(panda, {poses.front()}, K_x, settings);
  ASSERT_EQ(along.pose_relative_residual.size(), 5u);
  double worst_along = 0.0, worst_home = 0.0;
  for (std::size_t p = 0; p < poses.size(); ++p) {
    const Eigen::MatrixXd J = panda_jacobian(poses[p]);
    const double a = relative_mismatch(realised_stiffness(J, along.K_qp), K_x);
    const double h = relative_mismatch(realised_stiffness(J, home.K_qp), K_x);
    EXPECT_NEAR(a, along.pose_relative_residual[p], 1e-9) << "pose " << p;
    worst_along = std::max(worst_along, a);
    worst_home = std::max(worst_home, h);
  }
  EXPECT_NEAR(worst_along, along.relative_residual, 1e-9);
  EXPECT_LT(worst_along, worst_home);
  std::printf("worst over the motion: fitted along it %.4f, fitted at its first pose %.4f\n",
              worst_along, worst_home);
}

// K_qd,i = 2 ζ √(K_qp,i H̄_ii), H̄ the mean joint-space inertia diagonal over the poses, recomputed
// here from the model; cut to D_max and reported.
TEST(CartesianStiffness, DampingFollowsTheRatioWithTheJointInertia) {
  const robot::RobotModel& panda = testing::panda();
  const std::vector<Eigen::VectorXd> poses = {panda.home(),
                                              panda.home() + Eigen::VectorXd::Constant(7, 0.1)};
  Eigen::VectorXd H = Eigen::VectorXd::Zero(7);
  robot::RobotData data(panda);
  for (const Eigen::VectorXd& q : poses) {
    robot::update(panda, data, q, Eigen::VectorXd::Zero(7));
    H += 0.5 * robot::mass_matrix(data).diagonal();
  }
  const Eigen::MatrixXd K_x = diagonal({1000, 1000, 1000, 80, 80, 80});
  for (double zeta : {0.7, 1.0}) {
    JointStiffnessFitSettings settings;
    settings.K_default = panda.description().stiffness;
    settings.max_relative_residual = 1.0;
    settings.damping_ratio = zeta;
    settings.D_max = Eigen::VectorXd::Constant(7, 1e6);
    const JointStiffnessFit fit = fit_joint_gains(panda, poses, K_x, settings);
    ASSERT_EQ(fit.K_qd.size(), 7);
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(fit.K_qd(i), 2.0 * zeta * std::sqrt(fit.K_qp(i) * H(i)), 1e-9) << i;
    }
    EXPECT_TRUE(fit.damping_clamped.empty());
    // A damping bound below what the ratio needs: cut to it and reported.
    settings.D_max = Eigen::VectorXd::Constant(7, 5.0);
    const JointStiffnessFit cut = fit_joint_gains(panda, poses, K_x, settings);
    for (int i = 0; i < 7; ++i) EXPECT_LE(cut.K_qd(i), 5.0);
    EXPECT_FALSE(cut.damping_clamped.empty());
  }
  // ζ ≤ 0: not derived.
  JointStiffnessFitSettings none;
  none.damping_ratio = 0.0;
  none.max_relative_residual = 1.0;
  EXPECT_EQ(fit_joint_gains(panda, poses, K_x, none).K_qd.size(), 0);
}

// Position only (r = 3): the joints the position does not need keep the default stiffness
// instead of a cap, and the position stiffness is realised.
TEST(CartesianStiffness, PositionOnlyKeepsTheDefaultOnTheFreeJoints) {
  const robot::RobotModel& panda = testing::panda();
  const Eigen::MatrixXd K_x = diagonal({800, 800, 800});
  JointStiffnessFitSettings settings;
  settings.K_default = panda.description().stiffness;
  const JointStiffnessFit fit = fit_joint_gains(panda, {panda.home()}, K_x, settings);
  for (int i = 0; i < 7; ++i) {
    EXPECT_GT(fit.K_qp(i), 0.0);
    EXPECT_LE(fit.K_qp(i), kFitJointStiffnessMax);
  }
  const Eigen::MatrixXd J = panda_jacobian(panda.home()).topRows(3);
  EXPECT_NEAR(relative_mismatch(realised_stiffness(J, fit.K_qp), K_x), fit.relative_residual, 1e-9);
  std::printf("position only: K_qp [%g %g %g %g %g %g %g], relative residual %.2g\n", fit.K_qp(0),
              fit.K_qp(1), fit.K_qp(2), fit.K_qp(3), fit.K_qp(4), fit.K_qp(5), fit.K_qp(6),
              fit.relative_residual);
}

TEST(CartesianStiffness, BadInputIsRefused) {
  const Eigen::MatrixXd J = panda_jacobian(testing::panda().home());
  EXPECT_THROW(fit_joint_stiffness(J, diagonal({1, 1, 1})), std::invalid_argument);
  EXPECT_THROW(fit_joint_stiffness(J, -Eigen::MatrixXd::Identity(6, 6)), std::invalid_argument);
  EXPECT_THROW(fit_joint_gains(testing::panda(), {}, diagonal({1, 1, 1})), std::invalid_argument);
  EXPECT_THROW(fit_joint_gains(testing::panda(), {Eigen::VectorXd::Zero(3)}, diagonal({1, 1, 1})),
               std::invalid_argument);
}

// Issue 12.8 over stiffnesses and poses the other tests do not use: random diagonal and rotated
// K_x inside the configuration's range (10–3000 N/m, 1–300 N·m/rad, position only too) at random
// poses inside the joint ranges, and along motions of three of them. Whatever K_x: the gains stay
// inside the bounds, each reported residual is the realised J⁺ᵀ K_qp J⁺'s, an `ok` fit is within
// the threshold and a refused one's message names the residual.
TEST(CartesianStiffness, AnyStiffnessAnyPoseInsideTheBoundsOrRefusedByItsResidual) {
  std::mt19937 rng(128);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const robot::RobotModel& model = testing::panda();
  const robot::JointLimits& limits = model.limits();
  const auto random_q = [&] {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i)
      q(i) = limits.q_min(i) + (0.15 + 0.7 * unit(rng)) * (limits.q_max(i) - limits.q_min(i));
    return q;
  };
  const auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, unit(rng)); };
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int r = trial % 3 == 0 ? 3 : 6;
    Eigen::VectorXd k(r);
    for (int i = 0; i < r; ++i) k(i) = i < 3 ? log_uniform(10, 3000) : log_uniform(1, 300);
    // A rotated stiffness (the same rotation on the linear and angular blocks).
    const Eigen::Matrix3d R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    Eigen::MatrixXd K_x = Eigen::MatrixXd::Zero(r, r);
    K_x.topLeftCorner(3, 3) = R * k.head(3).asDiagonal() * R.transpose();
    if (r == 6) K_x.bottomRightCorner(3, 3) = R * k.tail(3).asDiagonal() * R.transpose();
    std::vector<Eigen::MatrixXd> jacobians;
    const int poses = trial % 2 == 0 ? 1 : 3;
    for (int p = 0; p < poses; ++p) jacobians.push_back(panda_jacobian(random_q()).topRows(r));
    JointStiffnessFitSettings settings;
    settings.K_default = model.description().stiffness;
    const JointStiffnessFit fit = fit_joint_stiffness(jacobians, K_x, settings);
    ASSERT_EQ(fit.K_qp.size(), 7);
    ASSERT_EQ(static_cast<int>(fit.pose_relative_residual.size()), poses);
    for (int i = 0; i < 7; ++i) {
      EXPECT_GT(fit.K_qp(i), 0.0) << "trial " << trial << " joint " << i + 1;
      EXPECT_LE(fit.K_qp(i), kFitJointStiffnessMax) << "trial " << trial << " joint " << i + 1;
    }
    double worst = 0.0;
    for (int p = 0; p < poses; ++p) {
      const Eigen::MatrixXd& J = jacobians[static_cast<std::size_t>(p)];
      const double mismatch = relative_mismatch(realised_stiffness(J, fit.K_qp), K_x);
      EXPECT_NEAR(mismatch, fit.pose_relative_residual[static_cast<std::size_t>(p)],
                  1e-7 * (1.0 + mismatch))
          << "trial " << trial << " pose " << p;
      worst = std::max(worst, mismatch);
    }
    EXPECT_NEAR(worst, fit.relative_residual, 1e-7 * (1.0 + worst)) << "trial " << trial;
    EXPECT_EQ(fit.ok, fit.relative_residual <= settings.max_relative_residual) << "trial " << trial;
    if (fit.ok) {
      ++accepted;
    } else {
      ++refused;
      EXPECT_NE(fit.message.find("relative residual"), std::string::npos) << fit.message;
    }
  }
  // Random diagonal K_x are almost never realisable by a diagonal K_qp (60 of 60 refused); one
  // built from a joint stiffness inside the bounds at a random pose is, and is fitted exactly.
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd K(7);
    for (int i = 0; i < 7; ++i) K(i) = log_uniform(100, 3000);
    const Eigen::MatrixXd J = panda_jacobian(random_q());
    const Eigen::MatrixXd K_x = realised_stiffness(J, K);
    JointStiffnessFitSettings settings;
    settings.K_default = model.description().stiffness;
    const JointStiffnessFit fit = fit_joint_stiffness(J, K_x, settings);
    EXPECT_TRUE(fit.ok) << "trial " << trial << ": " << fit.message;
    EXPECT_LT(fit.relative_residual, 1e-6) << "trial " << trial;
    EXPECT_LT(relative_mismatch(realised_stiffness(J, fit.K_qp), K_x), 1e-6) << "trial " << trial;
  }
  EXPECT_GT(refused, 0);
  std::printf("random K_x: accepted %d, refused %d\n", accepted, refused);
}

}  // namespace
}  // namespace ahqp::controller
