// The SO(3) maps against their defining properties.
#include "task_test_support.hpp"

#include <ahqp/tasks/so3.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace ahqp::tasks {
namespace {

using testing::random_pose;
using testing::random_vector;

TEST(So3, ExpInvertsLogOnRandomRotations) {
  std::mt19937 rng(1);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Matrix3d R = random_pose(rng).linear();
    const Eigen::Vector3d omega = log_rotation(R);
    EXPECT_LE(omega.norm(), M_PI + 1e-12);
    EXPECT_LT((exp_rotation(omega) - R).norm(), 1e-12);
  }
}

TEST(So3, LogInvertsExpBelowPi) {
  std::mt19937 rng(2);
  for (int k = 0; k < 200; ++k) {
    Eigen::Vector3d omega = random_vector(rng, 3);
    if (omega.norm() >= 3.0) omega *= 3.0 / omega.norm();
    EXPECT_LT((log_rotation(exp_rotation(omega)) - omega).norm(), 1e-10);
  }
  EXPECT_LT(log_rotation(Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(So3, ExpOfRotationVectorMatchesRodriguesFormula) {
  // R = I + sin θ [u]× + (1 − cos θ) [u]×², written out.
  std::mt19937 rng(3);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d omega = random_vector(rng, 3);
    const double theta = omega.norm();
    const Eigen::Vector3d u = omega / theta;
    Eigen::Matrix3d K;
    K << 0, -u.z(), u.y(), u.z(), 0, -u.x(), -u.y(), u.x(), 0;
    const Eigen::Matrix3d R =
        Eigen::Matrix3d::Identity() + std::sin(theta) * K + (1 - std::cos(theta)) * K * K;
    EXPECT_LT((exp_rotation(omega) - R).norm(), 1e-12);
  }
}

TEST(So3, PoseErrorAppliedForOneSecondReachesTheDesiredPose) {
  std::mt19937 rng(4);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Isometry3d X_d = random_pose(rng);
    const Eigen::Isometry3d X_a = random_pose(rng);
    const Eigen::Isometry3d X = integrate_pose(X_a, pose_error(X_d, X_a), 1.0);
    EXPECT_LT((X.matrix() - X_d.matrix()).norm(), 1e-10);
  }
}

TEST(So3, IntegratedPoseStaysOnSo3) {
  std::mt19937 rng(5);
  Eigen::Isometry3d X = random_pose(rng);
  const Vector6d v = random_vector(rng, 6);
  for (int k = 0; k < 20000; ++k) X = integrate_pose(X, v, 1e-3);
  EXPECT_LT((X.linear() * X.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  // A constant angular velocity in W for 20 s is one rotation exp(20 ω).
  const Eigen::Isometry3d X0 = [&] {
    std::mt19937 again(5);
    return random_pose(again);
  }();
  EXPECT_LT((X.linear() - exp_rotation(v.tail<3>() * 20.0) * X0.linear()).norm(), 1e-9);
  EXPECT_LT((X.translation() - X0.translation() - 20.0 * v.head<3>()).norm(), 1e-9);
}

}  // namespace
}  // namespace ahqp::tasks
