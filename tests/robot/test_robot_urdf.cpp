// Loading a URDF through MuJoCo's parser (tests/robot/data/two_link.urdf), and its caveat: fixed
// links are fused into their parent unless the URDF asks MuJoCo not to.
#include <ahqp/robot/robot_model.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using ahqp::robot::RobotData;
using ahqp::robot::RobotModel;

namespace {

const fs::path kData = fs::path(AHQP_SOURCE_DIR) / "tests/robot/data";

// The arm of two_link.urdf by hand: shoulder at (0, 0, 0.1), links 0.5 m and 0.4 m, point masses
// 1 kg at the end of the first link and 2 kg at the end of the second.
Eigen::Vector3d elbow_position(double q1) {
  return {0.5 * std::cos(q1), 0.5 * std::sin(q1), 0.1};
}
Eigen::Vector3d tool_position(double q1, double q2) {
  return elbow_position(q1) + Eigen::Vector3d(0.4 * std::cos(q1 + q2), 0.4 * std::sin(q1 + q2), 0);
}

TEST(UrdfModel, LoadsJointsLimitsAndKinematics) {
  const RobotModel model =
      RobotModel::load(kData / "two_link.urdf", kData / "two_link_limits.yaml");
  ASSERT_EQ(model.num_joints(), 2);
  EXPECT_EQ(model.joint_names()[1], "elbow");
  EXPECT_DOUBLE_EQ(model.limits().q_min(1), -2.5);
  EXPECT_DOUBLE_EQ(model.limits().q_max(0), 2.0);
  EXPECT_EQ(model.name(), "two_link");
  RobotData data(model);
  const double q1 = 0.3, q2 = -0.7;
  update(model, data, Eigen::Vector2d(q1, q2), Eigen::Vector2d::Zero());
  const Eigen::Isometry3d X_WE = frame_pose(model, data, model.frame_id("fore"));
  EXPECT_LE((X_WE.translation() - elbow_position(q1)).norm(), 1e-12);
  EXPECT_NEAR(std::atan2(X_WE.linear()(1, 0), X_WE.linear()(0, 0)), q1 + q2, 1e-12);
  // H_11 = Σ m r² about the shoulder (+ the 1e-6 kg·m² link inertias), g = 0 (axes along gravity).
  const double r2 = (tool_position(q1, q2) - Eigen::Vector3d(0, 0, 0.1)).squaredNorm();
  EXPECT_NEAR(mass_matrix(data)(0, 0), 1.0 * 0.25 + 2.0 * r2 + 2e-6, 1e-9);
  EXPECT_NEAR(mass_matrix(data)(1, 1), 2.0 * 0.16 + 1e-6, 1e-9);
  EXPECT_LE(gravity(data).norm(), 1e-12);
}

TEST(UrdfModel, FixedLinksAreFusedByDefaultSoTheFlangeFallsBackToTheLastJointsBody) {
  const RobotModel model =
      RobotModel::load(kData / "two_link.urdf", kData / "two_link_limits.yaml");
  EXPECT_EQ(model.find_frame("tool"), -1);  // fused into "fore"
  EXPECT_EQ(model.frame_name(model.flange_frame()), "fore");
  EXPECT_EQ(model.tool_frame(), model.flange_frame());
}

TEST(UrdfModel, FuseStaticFalseKeepsFixedLinksAsFrames) {
  const fs::path dir = fs::temp_directory_path() / "ahqp_robot_urdf_keep";
  fs::create_directories(dir);
  std::ifstream in(kData / "two_link.urdf");
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  const std::string tag = "<robot name=\"two_link\">";
  urdf.replace(urdf.find(tag), tag.size(),
               tag + "<mujoco><compiler fusestatic=\"false\"/></mujoco>");
  std::ofstream(dir / "two_link.urdf") << urdf;
  std::ofstream(dir / "limits.yaml") << "dq_max: [1, 1]\nddq_max: [1, 1]\ndddq_max: [1, 1]\n"
                                        "tau_max: [1, 1]\ndtau_max: [1, 1]\ntool_frame: tool\n";
  const RobotModel model = RobotModel::load(dir / "two_link.urdf");
  ASSERT_GE(model.find_frame("tool"), 0);
  EXPECT_EQ(model.frame_name(model.tool_frame()), "tool");
  RobotData data(model);
  update(model, data, Eigen::Vector2d(0.3, -0.7), Eigen::Vector2d::Zero());
  EXPECT_LE(
      (frame_pose(model, data, model.tool_frame()).translation() - tool_position(0.3, -0.7)).norm(),
      1e-12);
  fs::remove_all(dir);
}

}  // namespace
