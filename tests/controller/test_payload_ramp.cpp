// Controller::set_payload with a ramp: the model's gravity torque moves linearly from the old
// payload's to the new one's over the ramp's ticks (against a controller given the payload at
// once), a new call mid-ramp continues from where the ramp is, reset() completes it, and bad
// input changes nothing.
#include "panda_fixture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ahqp::controller {
namespace {

using testing::panda;

robot::Payload object(double mass) {
  robot::Payload payload;
  payload.mass = mass;
  payload.com = Eigen::Vector3d(0.02, -0.01, 0.06);
  payload.inertia = Eigen::Vector3d(2e-3, 3e-3, 4e-3).asDiagonal();
  return payload;
}

// A controller held still at home: every tick's g is the model's gravity torque there.
struct Still {
  Still() : controller(panda(), make_default_stack(panda(), {}), testing::kinematic_settings()) {
    controller.reset(panda().home(), Eigen::VectorXd::Zero(7));
  }
  const Eigen::VectorXd& tick() {
    controller.tick(panda().home(), Eigen::VectorXd::Zero(7));
    return controller.data().context.g;
  }
  Controller controller;
};

TEST(PayloadRamp, GravityTorqueMovesLinearlyToTheStepsValue) {
  Still ramped, stepped;
  const Eigen::VectorXd g0 = ramped.tick();
  stepped.tick();
  ASSERT_EQ(stepped.controller.set_payload(object(1.5)), robot::PayloadError::none);
  const Eigen::VectorXd g1 = stepped.tick();
  ASSERT_GT((g1 - g0).norm(), 1.0);  // the object weighs several N·m at home
  ASSERT_EQ(ramped.controller.set_payload(object(1.5), 0.05), robot::PayloadError::none);
  for (int k = 1; k <= 60; ++k) {
    const double s = std::min(1.0, k / 50.0);
    const Eigen::VectorXd expected = g0 + s * (g1 - g0);
    EXPECT_LT((ramped.tick() - expected).norm(), 1e-9 * g1.norm()) << "tick " << k;
  }
}

TEST(PayloadRamp, ANewCallContinuesFromWhereTheRampIsAndResetCompletesIt) {
  Still still;
  const Eigen::VectorXd g0 = still.tick();
  ASSERT_EQ(still.controller.set_payload(object(1.5), 0.1), robot::PayloadError::none);
  Eigen::VectorXd g = g0;
  for (int k = 0; k < 40; ++k) g = still.tick();
  // Release mid-ramp: back towards no payload, from the 40 % reached, without a jump.
  ASSERT_EQ(still.controller.set_payload(robot::Payload{}, 0.1), robot::PayloadError::none);
  double largest_step = 0.0;
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd next = still.tick();
    largest_step = std::max(largest_step, (next - g).lpNorm<Eigen::Infinity>());
    g = next;
  }
  EXPECT_LT((g - g0).norm(), 1e-9 * g0.norm());
  // Each step is the release ramp's: the 40 % reached spread over 100 ticks (a restart from the
  // old starting point, or a jump to it, would take a larger one).
  Still stepped;
  stepped.tick();
  stepped.controller.set_payload(object(1.5));
  const Eigen::VectorXd g1 = stepped.tick();
  const double full = (g1 - g0).lpNorm<Eigen::Infinity>();
  EXPECT_LE(largest_step, 0.4 * full / 100.0 * (1.0 + 1e-6));
  // reset() completes a ramp at once.
  still.controller.set_payload(object(1.5), 10.0);
  still.controller.reset(panda().home(), Eigen::VectorXd::Zero(7));
  EXPECT_LT((still.controller.data().context.g - g1).norm(), 1e-9 * g1.norm());
}

// The mass matrix mid-ramp is that of the mixture (robot::interpolate) given at once, the ramp
// takes exactly ramp / Δt ticks, and then the model holds the requested payload itself.
TEST(PayloadRamp, MassMatrixFollowsTheMixtureAndTheRampEndsOnTheRequestedPayload) {
  Still ramped;
  robot::Payload from = object(0.8);
  from.com = Eigen::Vector3d(-0.03, 0.04, 0.02);
  ramped.controller.set_payload(from);
  ramped.tick();
  const robot::Payload to = object(1.5);
  ASSERT_EQ(ramped.controller.set_payload(to, 0.01), robot::PayloadError::none);
  for (int k = 1; k <= 10; ++k) {
    ramped.tick();
    const Eigen::MatrixXd H = ramped.controller.data().context.H;
    Still mixed;
    mixed.controller.set_payload(robot::interpolate(from, to, k / 10.0));
    mixed.tick();
    EXPECT_LT((H - mixed.controller.data().context.H).norm(), 1e-12) << "tick " << k;
    const bool done = k == 10;
    EXPECT_EQ(ramped.controller.robot_data().payload().com == to.com, done) << "tick " << k;
  }
  EXPECT_EQ(ramped.controller.robot_data().payload().mass, to.mass);
  EXPECT_EQ(ramped.controller.robot_data().payload().inertia, to.inertia);
  // A ramp shorter than a tick is over after one.
  ASSERT_EQ(ramped.controller.set_payload(from, 1e-4), robot::PayloadError::none);
  ramped.tick();
  EXPECT_EQ(ramped.controller.robot_data().payload().com, from.com);
}

TEST(PayloadRamp, ABadCallDuringARampLeavesItGoing) {
  Still ramped, undisturbed;
  ramped.tick();
  undisturbed.tick();
  ramped.controller.set_payload(object(1.5), 0.05);
  undisturbed.controller.set_payload(object(1.5), 0.05);
  for (int k = 0; k < 20; ++k) {
    ramped.tick();
    undisturbed.tick();
  }
  EXPECT_EQ(ramped.controller.set_payload(object(1.0), -1.0), robot::PayloadError::bad_ramp_time);
  EXPECT_EQ(ramped.controller.set_payload(object(-1.0), 0.1), robot::PayloadError::negative_mass);
  for (int k = 0; k < 40; ++k) EXPECT_EQ(ramped.tick(), undisturbed.tick()) << "tick " << k;
}

TEST(PayloadRamp, BadInputChangesNothing) {
  Still still;
  const Eigen::VectorXd g0 = still.tick();
  EXPECT_EQ(still.controller.set_payload(object(1.0), -0.1), robot::PayloadError::bad_ramp_time);
  EXPECT_EQ(still.controller.set_payload(object(1.0), std::numeric_limits<double>::quiet_NaN()),
            robot::PayloadError::bad_ramp_time);
  EXPECT_EQ(still.controller.set_payload(object(1.0), std::numeric_limits<double>::infinity()),
            robot::PayloadError::bad_ramp_time);
  EXPECT_EQ(still.controller.set_payload(object(-1.0), 0.1), robot::PayloadError::negative_mass);
  EXPECT_EQ(still.tick(), g0);
}

}  // namespace
}  // namespace ahqp::controller
