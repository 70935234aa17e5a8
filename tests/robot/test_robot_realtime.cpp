// The per-tick functions never allocate: Eigen's malloc check is off, a global operator-new hook
// counts every C++ allocation around the calls, and (glibc) a malloc/calloc/realloc wrapper counts
// the C allocations, so MuJoCo's C code is covered too.
#include "panda_reference.hpp"

#include <ahqp/robot/robot_model.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "../common/allocation_counter.hpp"

using ahqp::test_support::allocation_counts;

namespace ref = panda_reference;
using ahqp::robot::Payload;
using ahqp::robot::PayloadError;
using ahqp::robot::RobotData;
using ahqp::robot::RobotModel;

namespace {

TEST(RobotRealtime, TickFunctionsDoNotAllocate) {
  const RobotModel model = RobotModel::load(ref::kPandaFile);
  RobotData data(model);
  const int n = model.num_joints();
  Eigen::VectorXd q = ref::ready_pose(), dq = Eigen::VectorXd::Constant(n, 0.3);
  Eigen::VectorXd ddq = Eigen::VectorXd::Constant(n, 1.0), tau(n);
  Eigen::MatrixXd J(6, n), J_point(6, n);
  Payload payload;
  payload.mass = 1.2;
  payload.com = Eigen::Vector3d(0.0, 0.01, 0.05);
  payload.inertia = Eigen::Vector3d(0.003, 0.003, 0.002).asDiagonal();
  const int tool = model.tool_frame(), link4 = model.frame_id("link4");
  double checksum = 0.0;

  const auto before = allocation_counts();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int tick = 0; tick < 100; ++tick) {
    q(0) = 0.001 * tick;
    payload.mass = 1.0 + 0.01 * tick;
    EXPECT_EQ(data.set_payload(payload), PayloadError::none);
    update(model, data, q, dq);
    const Eigen::Isometry3d X_WT = frame_pose(model, data, tool);
    frame_jacobian(model, data, tool, J);
    point_jacobian(model, data, link4, X_WT.translation(), J_point);
    inverse_dynamics(model, data, ddq, tau);
    checksum += tau.sum() + gravity(data).sum() + bias(data).sum() + mass_matrix(data)(0, 0) +
                J(0, 0) + J_point(1, 1);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const auto during = allocation_counts() - before;

  EXPECT_EQ(during.cpp, 0);
  EXPECT_EQ(during.c, 0);
  EXPECT_TRUE(std::isfinite(checksum));
  // The hooks see allocations at all (so the zeros above are meaningful): a new RobotData
  // allocates through operator new (Eigen, the impl) and through malloc (MuJoCo's mjData).
  const auto probe = allocation_counts();
  { const RobotData another(model); }
  EXPECT_GT(allocation_counts().cpp, probe.cpp);
  EXPECT_GT(allocation_counts().c, probe.c);
}

}  // namespace
