// The manipulability gradient against central finite differences of w(q) = √det(J Jᵀ) on random
// serial chains whose kinematics are written out here.
#include "task_test_support.hpp"

#include <ahqp/tasks/manipulability_task.hpp>

#include <gtest/gtest.h>

#include <vector>

namespace ahqp::tasks {
namespace {

// A chain of revolute joints: joint i rotates about the z axis of frame i, and frame i is
// placed by a fixed transform from the previous joint's rotated frame.
struct Chain {
  std::vector<Eigen::Isometry3d> fixed;  // n + 1 (the last one places the tool)
};

Eigen::MatrixXd geometric_jacobian(const Chain& chain, const Eigen::VectorXd& q) {
  const int n = static_cast<int>(q.size());
  std::vector<Eigen::Vector3d> z(n), p(n);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < n; ++i) {
    X = X * chain.fixed[i];
    z[i] = X.linear().col(2);
    p[i] = X.translation();
    X = X * Eigen::AngleAxisd(q(i), Eigen::Vector3d::UnitZ());
  }
  X = X * chain.fixed[n];
  Eigen::MatrixXd J(6, n);
  for (int i = 0; i < n; ++i) {
    J.col(i) << z[i].cross(X.translation() - p[i]), z[i];
  }
  return J;
}

double manipulability(const Eigen::MatrixXd& J, int rows) {
  return std::sqrt((J.topRows(rows) * J.topRows(rows).transpose()).determinant());
}

TEST(ManipulabilityGradient, MatchesFiniteDifferencesOnRandomChains) {
  std::mt19937 rng(20);
  for (int rows : {6, 3}) {
    for (int k = 0; k < 20; ++k) {
      Chain chain;
      for (int i = 0; i < 8; ++i) chain.fixed.push_back(testing::random_pose(rng));
      const Eigen::VectorXd q = testing::random_vector(rng, 7);
      const Eigen::MatrixXd J = geometric_jacobian(chain, q);
      Eigen::VectorXd gradient(7);
      const double w = manipulability_gradient(J, rows, gradient);
      EXPECT_NEAR(w, manipulability(J, rows), 1e-10 * w);
      const double h = 1e-6;
      for (int j = 0; j < 7; ++j) {
        Eigen::VectorXd q_plus = q, q_minus = q;
        q_plus(j) += h;
        q_minus(j) -= h;
        const double fd = (manipulability(geometric_jacobian(chain, q_plus), rows) -
                           manipulability(geometric_jacobian(chain, q_minus), rows)) /
                          (2 * h);
        EXPECT_NEAR(gradient(j), fd, 1e-6 * (1.0 + std::abs(fd))) << "joint " << j;
      }
    }
  }
}

TEST(ManipulabilityTask, RowsAskTheJointsToClimbTheGradient) {
  std::mt19937 rng(21);
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context = testing::random_context(rng, layout, limits);
  const double gain = 0.5;
  const ManipulabilityTask task(gain);
  testing::RowBuffers rows(task, layout);
  rows.write(task, context);
  Eigen::VectorXd gradient(7);
  manipulability_gradient(context.J, 6, gradient);
  const Eigen::VectorXd chi = testing::random_vector(rng, 13);
  EXPECT_LT((rows.A * chi - rows.b - (chi.head(7) - gain * gradient)).norm(), 1e-12);
}

}  // namespace
}  // namespace ahqp::tasks
