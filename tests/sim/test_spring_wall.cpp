#include <ahqp/sim/spring_wall.hpp>

#include <gtest/gtest.h>

#include <stdexcept>

namespace ahqp::sim {
namespace {

SpringWallSettings wall_at_x() {
  SpringWallSettings s;
  s.point = Eigen::Vector3d(0.6, 0, 0);
  s.normal = Eigen::Vector3d(-2, 0, 0);  // free side towards the robot (x < 0.6)
  s.stiffness = 1e5;
  s.damping = 200.0;
  return s;
}

TEST(SpringWall, PushesOutWithStiffnessTimesDepthPlusDamping) {
  const SpringWall wall(wall_at_x());
  const Eigen::Vector3d p(0.602, 0.1, 0.3);  // 2 mm inside
  EXPECT_NEAR(wall.penetration(p), 0.002, 1e-15);
  const Eigen::Vector3d f = wall.force(p, Eigen::Vector3d(0.01, 0.5, 0));  // moving further in
  EXPECT_NEAR(f.x(), -(1e5 * 0.002 + 200.0 * 0.01), 1e-9);
  EXPECT_EQ(f.y(), 0.0);  // frictionless: tangential velocity gives no force
  EXPECT_EQ(f.z(), 0.0);
}

TEST(SpringWall, NeverPullsAndIsZeroOnTheFreeSide) {
  const SpringWall wall(wall_at_x());
  EXPECT_EQ(wall.force(Eigen::Vector3d(0.59, 0, 0), Eigen::Vector3d(1, 0, 0)),
            Eigen::Vector3d::Zero());
  // Inside but leaving fast: the damping would pull; the force is clipped at zero.
  EXPECT_EQ(wall.force(Eigen::Vector3d(0.6001, 0, 0), Eigen::Vector3d(-1, 0, 0)),
            Eigen::Vector3d::Zero());
}

TEST(SpringWall, InvalidSettingsNameTheField) {
  SpringWallSettings s = wall_at_x();
  s.stiffness = 0.0;
  EXPECT_THROW(SpringWall wall(s), std::invalid_argument);
  EXPECT_NE(s.validate().find("stiffness"), std::string::npos);
  s = wall_at_x();
  s.normal.setZero();
  EXPECT_NE(s.validate().find("normal"), std::string::npos);
}

}  // namespace
}  // namespace ahqp::sim
