// Rows that read other frames of the robot (kinematic loop (20), half-spaces for points along the
// chain) against finite differences of the shipped Panda's frame poses.
#include "task_test_support.hpp"

#include <ahqp/robot/robot_model.hpp>
#include <ahqp/tasks/chain_half_space_constraint.hpp>
#include <ahqp/tasks/kinematic_loop_constraint.hpp>

#include <gtest/gtest.h>

#include <string>

namespace ahqp::tasks {
namespace {

const robot::RobotModel& panda() {
  static const robot::RobotModel model =
      robot::RobotModel::load(std::string(AHQP_SOURCE_DIR) + "/models/panda/panda.xml");
  return model;
}

// Velocity (in W) of the point X_WF(q) · offset when q moves along dq, by central differences.
Eigen::Vector3d point_velocity_fd(int frame, const Eigen::Vector3d& offset,
                                  const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  robot::RobotData data(panda());
  const double h = 1e-6;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  robot::update(panda(), data, q + h * dq, zero);
  const Eigen::Vector3d plus = robot::frame_pose(panda(), data, frame) * offset;
  robot::update(panda(), data, q - h * dq, zero);
  const Eigen::Vector3d minus = robot::frame_pose(panda(), data, frame) * offset;
  return (plus - minus) / (2 * h);
}

struct PandaContext {
  explicit PandaContext(std::mt19937& rng)
      : limits(panda().limits()), data(panda()), context({Layout::kAugmented, 7, 6}) {
    q = panda().home() + testing::random_vector(rng, 7, 0.3);
    robot::update(panda(), data, q, Eigen::VectorXd::Zero(7));
    context.q = q;
    context.limits = &limits;
    context.model = &panda();
    context.data = &data;
  }
  robot::JointLimits limits;
  robot::RobotData data;
  TickContext context;
  Eigen::VectorXd q;
};

TEST(KinematicLoopConstraint, RowsAreTheRelativeVelocityOfTheTwoFrames) {
  std::mt19937 rng(60);
  const int a = panda().find_frame("flange");
  const int b = panda().tool_frame();
  ASSERT_GE(a, 0);
  for (int k = 0; k < 5; ++k) {
    PandaContext p(rng);
    const KinematicLoopConstraint loop(7, a, b, 3);
    testing::RowBuffers rows(loop, p.context.layout);
    rows.write(loop, p.context);
    const Eigen::VectorXd chi = testing::random_vector(rng, 13);
    // (20): (J_1 − J_2) q̇, the velocity of frame 1's origin relative to frame 2's.
    const Eigen::Vector3d expected =
        point_velocity_fd(a, Eigen::Vector3d::Zero(), p.q, chi.head(7)) -
        point_velocity_fd(b, Eigen::Vector3d::Zero(), p.q, chi.head(7));
    EXPECT_LT((rows.A * chi - rows.b - expected).norm(), 1e-6 * (1 + expected.norm()));
  }
}

TEST(ChainHalfSpaceConstraint, RowIsThePointsNormalVelocityAndTheDamperBound) {
  std::mt19937 rng(61);
  const int elbow = panda().find_frame("link4");
  ASSERT_GE(elbow, 0);
  const Eigen::Vector3d offset(0.02, -0.03, 0.05);
  const HalfSpace plane{Eigen::Vector3d(0.3, -0.2, 0.9).normalized(), 0.9};
  const double gamma = 0.05;
  for (int k = 0; k < 5; ++k) {
    PandaContext p(rng);
    const ChainHalfSpaceConstraint constraint(7, {{elbow, offset}}, {plane}, gamma);
    testing::RowBuffers rows(constraint, p.context.layout);
    rows.write(constraint, p.context);
    const Eigen::VectorXd chi = testing::random_vector(rng, 13);
    const double normal_velocity =
        plane.normal.dot(point_velocity_fd(elbow, offset, p.q, chi.head(7)));
    EXPECT_NEAR((rows.C * chi)(0), normal_velocity, 1e-6 * (1 + std::abs(normal_velocity)));
    const Eigen::Vector3d p_W = robot::frame_pose(panda(), p.data, elbow) * offset;
    EXPECT_NEAR(rows.upper(0), gamma * (plane.offset - plane.normal.dot(p_W)) / p.context.dt, 1e-9);
    EXPECT_TRUE(std::isinf(rows.lower(0)) && rows.lower(0) < 0);
  }
}

}  // namespace
}  // namespace ahqp::tasks
