// The impedance law (5) and the output limiter, against their definitions.
#include <ahqp/controller/joint_impedance.hpp>

#include <gtest/gtest.h>

#include <random>

namespace ahqp::controller {
namespace {

Eigen::VectorXd random_vector(std::mt19937& rng, int n, double scale) {
  std::normal_distribution<double> normal;
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = scale * normal(rng);
  return v;
}

TEST(JointImpedance, IsEquationFive) {
  std::mt19937 rng(40);
  const Eigen::VectorXd K = random_vector(rng, 7, 100).cwiseAbs();
  const Eigen::VectorXd D = random_vector(rng, 7, 10).cwiseAbs();
  const Eigen::VectorXd q_d = random_vector(rng, 7, 1), dq_d = random_vector(rng, 7, 1);
  const Eigen::VectorXd q = random_vector(rng, 7, 1), dq = random_vector(rng, 7, 1);
  const Eigen::VectorXd g = random_vector(rng, 7, 10);
  Eigen::VectorXd tau(7);
  joint_impedance(K, D, q_d, dq_d, q, dq, g, tau);
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(tau(i), D(i) * (dq_d(i) - dq(i)) + K(i) * (q_d(i) - q(i)) + g(i), 1e-12);
  }
}

TEST(LimitTorque, KeepsTheCommandWithinBothLimitsAndCountsEngagements) {
  std::mt19937 rng(41);
  const Eigen::VectorXd tau_max = Eigen::VectorXd::Constant(7, 87.0);
  const Eigen::VectorXd dtau_max = Eigen::VectorXd::Constant(7, 1000.0);
  const double dt = 1e-3;
  Eigen::VectorXd tau_prev = Eigen::VectorXd::Zero(7), tau(7);
  int saturated = 0, rate_limited = 0;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::VectorXd wanted = random_vector(rng, 7, 60.0);
    const TorqueLimiting limiting = limit_torque(wanted, tau_prev, tau_max, dtau_max, dt, tau);
    bool any_above = false, any_fast = false;
    for (int i = 0; i < 7; ++i) {
      EXPECT_LE(std::abs(tau(i)), tau_max(i));
      EXPECT_LE(std::abs(tau(i) - tau_prev(i)), dtau_max(i) * dt * (1 + 1e-12));
      const double clamped = std::clamp(wanted(i), -tau_max(i), tau_max(i));
      any_above = any_above || clamped != wanted(i);
      any_fast = any_fast || std::abs(clamped - tau_prev(i)) > dtau_max(i) * dt;
      // Within the limits the command is exactly the wanted torque.
      if (clamped == wanted(i) && std::abs(clamped - tau_prev(i)) <= dtau_max(i) * dt) {
        EXPECT_EQ(tau(i), wanted(i));
      }
    }
    EXPECT_EQ(limiting.saturated, any_above);
    EXPECT_EQ(limiting.rate_limited, any_fast);
    saturated += limiting.saturated;
    rate_limited += limiting.rate_limited;
    tau_prev = tau;
  }
  EXPECT_GT(saturated, 0);
  EXPECT_GT(rate_limited, 0);
}

}  // namespace
}  // namespace ahqp::controller
