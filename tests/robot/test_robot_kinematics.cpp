// Forward kinematics and Jacobians of the Panda model against the DH table and finite differences.
#include "panda_reference.hpp"

#include <ahqp/robot/robot_model.hpp>

#include <gtest/gtest.h>

#include <string>

namespace ref = panda_reference;
using ahqp::robot::RobotData;
using ahqp::robot::RobotModel;

namespace {

using ref::kPandaFile;
using ref::zero_velocity;

void expect_pose_near(const Eigen::Isometry3d& actual, const Eigen::Isometry3d& expected,
                      double tolerance, const std::string& what) {
  EXPECT_LE((actual.translation() - expected.translation()).norm(), tolerance) << what;
  EXPECT_LE(ref::rotation_vector(expected.linear().transpose() * actual.linear()).norm(), tolerance)
      << what;
}

class PandaKinematics : public ::testing::Test {
 protected:
  RobotModel model = RobotModel::load(kPandaFile);
  RobotData data{model};
};

TEST_F(PandaKinematics, JointNamesAndLimitsMatchTheTables) {
  ASSERT_EQ(model.num_joints(), ref::kJoints);
  for (int i = 0; i < ref::kJoints; ++i) {
    EXPECT_EQ(model.joint_names()[i], "joint" + std::to_string(i + 1));
    EXPECT_DOUBLE_EQ(model.limits().q_min(i), ref::kQMin[i]);
    EXPECT_DOUBLE_EQ(model.limits().q_max(i), ref::kQMax[i]);
  }
  // Table 2 (tau_max), table 3 (tool velocity limits).
  EXPECT_DOUBLE_EQ(model.limits().tau_max(0), 87.0);
  EXPECT_DOUBLE_EQ(model.limits().tau_max(6), 12.0);
  EXPECT_DOUBLE_EQ(model.limits().dq_max(4), 2.61);
  EXPECT_DOUBLE_EQ(model.limits().ddq_max(1), 7.5);
  EXPECT_DOUBLE_EQ(model.limits().dddq_max(6), 10000.0);
  EXPECT_DOUBLE_EQ(model.limits().dtau_max(3), 1000.0);
  EXPECT_DOUBLE_EQ(model.limits().tool_linear_velocity_max, 1.7);
  EXPECT_DOUBLE_EQ(model.limits().tool_angular_velocity_max, 2.5);
  EXPECT_LE((model.home() - ref::ready_pose()).norm(), 1e-12);
  // The file's joint damping (panda-parameters.md: 1 N·m·s/rad on every arm joint).
  ASSERT_EQ(model.joint_damping().size(), 7);
  EXPECT_EQ(model.joint_damping(), Eigen::VectorXd::Ones(7));
}

TEST_F(PandaKinematics, LinkFramesMatchTheDhTableAtRandomConfigurations) {
  std::mt19937 rng(20261213);
  for (int sample = 0; sample < 200; ++sample) {
    const Eigen::VectorXd q = ref::random_configuration(rng);
    update(model, data, q, zero_velocity());
    const ref::Frames expected = ref::forward_kinematics(q);
    for (int i = 0; i <= ref::kJoints; ++i) {
      const std::string link = "link" + std::to_string(i);
      expect_pose_near(frame_pose(model, data, model.frame_id(link)), expected.link[i], 1e-9, link);
    }
    expect_pose_near(frame_pose(model, data, model.flange_frame()), expected.flange, 1e-9,
                     "flange");
    expect_pose_near(frame_pose(model, data, model.frame_id("hand")), expected.hand, 1e-9, "hand");
    expect_pose_near(frame_pose(model, data, model.tool_frame()), expected.tcp, 1e-9, "tcp");
  }
}

TEST_F(PandaKinematics, ToolCentrePointAtTheReadyPose) {
  update(model, data, ref::ready_pose(), zero_velocity());
  const Eigen::Isometry3d X_WT = frame_pose(model, data, model.tool_frame());
  expect_pose_near(X_WT, ref::forward_kinematics(ref::ready_pose()).tcp, 1e-12, "tcp");
  // The scout's check value (rounded to 0.1 mm), z axis pointing down.
  EXPECT_LE((X_WT.translation() - Eigen::Vector3d(0.3069, 0.0, 0.4869)).norm(), 1e-4);
  EXPECT_LE((X_WT.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  const Eigen::Isometry3d X_WF = frame_pose(model, data, model.flange_frame());
  EXPECT_LE((X_WF.translation() - Eigen::Vector3d(0.3069, 0.0, 0.5903)).norm(), 1e-4);
}

// Column i of J from central differences: linear (p(q+h) − p(q−h)) / 2h, angular the rotation
// vector of R(q+h) R(q−h)ᵀ / 2h. `position` maps a pose to the tracked point.
template <typename Point>
Eigen::MatrixXd finite_difference_jacobian(const RobotModel& model, RobotData& data, int frame,
                                           const Eigen::VectorXd& q, Point&& point) {
  const double h = 1e-6;
  Eigen::MatrixXd J(6, q.size());
  for (int i = 0; i < q.size(); ++i) {
    Eigen::VectorXd plus = q, minus = q;
    plus(i) += h;
    minus(i) -= h;
    update(model, data, plus, zero_velocity());
    const Eigen::Isometry3d X_plus = frame_pose(model, data, frame);
    update(model, data, minus, zero_velocity());
    const Eigen::Isometry3d X_minus = frame_pose(model, data, frame);
    J.block<3, 1>(0, i) = (point(X_plus) - point(X_minus)) / (2 * h);
    J.block<3, 1>(3, i) =
        ref::rotation_vector(X_plus.linear() * X_minus.linear().transpose()) / (2 * h);
  }
  update(model, data, q, zero_velocity());
  return J;
}

TEST_F(PandaKinematics, FrameJacobiansMatchFiniteDifferencesAndTheDhGeometry) {
  std::mt19937 rng(7);
  const int frames[] = {model.tool_frame(), model.flange_frame(), model.frame_id("link4"),
                        model.frame_id("hand")};
  Eigen::MatrixXd J(6, ref::kJoints);
  for (int sample = 0; sample < 30; ++sample) {
    const Eigen::VectorXd q = ref::random_configuration(rng);
    for (const int frame : frames) {
      const Eigen::MatrixXd J_fd = finite_difference_jacobian(
          model, data, frame, q, [](const Eigen::Isometry3d& X) { return X.translation(); });
      frame_jacobian(model, data, frame, J);
      EXPECT_LE((J - J_fd).cwiseAbs().maxCoeff(), 1e-6) << model.frame_name(frame);
    }
    // Against the test's own geometric Jacobian of the TCP (moves with link 7).
    const ref::Frames f = ref::forward_kinematics(q);
    frame_jacobian(model, data, model.tool_frame(), J);
    EXPECT_LE((J - ref::point_jacobian(f, 7, f.tcp.translation())).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST_F(PandaKinematics, PointJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(11);
  Eigen::MatrixXd J(6, ref::kJoints);
  for (int sample = 0; sample < 30; ++sample) {
    const Eigen::VectorXd q = ref::random_configuration(rng);
    for (const char* name : {"link3", "link5", "link7"}) {
      const int frame = model.frame_id(name);
      update(model, data, q, zero_velocity());
      // A point fixed on the link, 5-10 cm off its origin, given in W at q.
      const Eigen::Vector3d p_B(0.05, -0.07, 0.1);
      const Eigen::Vector3d p_W = frame_pose(model, data, frame) * p_B;
      point_jacobian(model, data, frame, p_W, J);
      const Eigen::MatrixXd J_fd = finite_difference_jacobian(
          model, data, frame, q,
          [&](const Eigen::Isometry3d& X) { return Eigen::Vector3d(X * p_B); });
      EXPECT_LE((J - J_fd).cwiseAbs().maxCoeff(), 1e-6) << name;
    }
  }
}

TEST_F(PandaKinematics, FramesAreLookedUpSitesFirstThenBodies) {
  EXPECT_EQ(model.frame_name(model.tool_frame()), "tcp");
  EXPECT_EQ(model.frame_name(model.flange_frame()), "flange");
  EXPECT_EQ(model.find_frame("no_such_frame"), -1);
  EXPECT_EQ(model.find_frame(""), -1);
  EXPECT_LT(model.frame_id("tcp"), model.frame_id("link0"));
  for (int frame = 0; frame < model.num_frames(); ++frame) {
    if (!model.frame_name(frame).empty()) {
      EXPECT_EQ(model.find_frame(model.frame_name(frame)), frame);
    }
  }
}

}  // namespace
