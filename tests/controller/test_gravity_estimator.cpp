// The gravity-error estimate (issue 12.4) against loads MuJoCo computes independently: the
// regressor against the gravity of a payload, identification at one pose, learning across poses,
// the freeze at rest (a slow pull is not learned), the bounds, and the allocation-free tick.
#include "../common/allocation_counter.hpp"
#include "panda_fixture.hpp"

#include <ahqp/controller/gravity_estimator.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ahqp::controller {
namespace {

using testing::panda;

constexpr double kDt = 1e-3;

robot::Payload test_payload() {
  robot::Payload payload;
  payload.mass = 2.5;
  payload.com = Eigen::Vector3d(0.02, -0.01, 0.06);
  return payload;
}

// q within the middle of the ranges, reproducibly.
Eigen::VectorXd random_pose(std::mt19937_64& rng) {
  const robot::JointLimits& limits = panda().limits();
  std::uniform_real_distribution<double> u(0.2, 0.8);
  Eigen::VectorXd q(7);
  for (int i = 0; i < 7; ++i) q(i) = limits.q_min(i) + u(rng) * (limits.q_max(i) - limits.q_min(i));
  return q;
}

// g(q) with the payload minus without: the gravity error of a controller not told of it.
Eigen::VectorXd payload_gravity(const Eigen::VectorXd& q, const robot::Payload& payload) {
  robot::RobotData with(panda()), without(panda());
  EXPECT_EQ(with.set_payload(payload), robot::PayloadError::none);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  robot::update(panda(), with, q, zero);
  robot::update(panda(), without, q, zero);
  return robot::gravity(with) - robot::gravity(without);
}

// Holds the model arm at rest at q with τ = g_true: the observer sees g_model − g_true.
struct RestingArm {
  explicit RestingArm(GravityEstimator& estimator_in)
      : estimator(estimator_in), data(panda()), zero(Eigen::VectorXd::Zero(7)) {}
  void place(const Eigen::VectorXd& q, const robot::Payload& payload) {
    robot::update(panda(), data, q, Eigen::VectorXd::Zero(7));
    tau = robot::gravity(data) + payload_gravity(q, payload);
  }
  void ticks(int count, double weight, bool window = true) {
    for (int k = 0; k < count; ++k) estimator.update(kDt, data, zero, tau, weight, window);
  }
  GravityEstimator& estimator;
  robot::RobotData data;
  Eigen::VectorXd zero;  // q̇ at rest (sized once: the ticks must not allocate)
  Eigen::VectorXd tau;
};

TEST(GravityEstimator, RegressorReproducesTheGravityOfAPayload) {
  GravityEstimator estimator(panda());
  std::mt19937_64 rng(7);
  robot::RobotData data(panda());
  Eigen::MatrixXd Y(7, 28);
  const robot::Payload payload = test_payload();
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = random_pose(rng);
    robot::update(panda(), data, q, Eigen::VectorXd::Zero(7));
    estimator.regressor(data, Y);
    // The payload's mass and first moment in the frame of joint 7's body.
    const int body = panda().joint_body(6).frame;
    const Eigen::Isometry3d X_BF = robot::frame_pose(panda(), data, body).inverse() *
                                   robot::frame_pose(panda(), data, panda().flange_frame());
    Eigen::VectorXd theta = Eigen::VectorXd::Zero(28);
    theta(24) = payload.mass;
    theta.segment<3>(25) = payload.mass * (X_BF * payload.com);
    const Eigen::VectorXd expected = payload_gravity(q, payload);
    EXPECT_LT((Y * theta - expected).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    EXPECT_GT(expected.cwiseAbs().maxCoeff(), 1.0);  // a real load, not a vacuous match
  }
}

TEST(GravityEstimator, IdentifiesAnUnknownPayloadAtOnePoseWithinTheWindow) {
  GravityEstimatorSettings settings;
  settings.friction_torque = 0.0;  // no friction here: the dead zone would keep its 1 N·m
  GravityEstimator estimator(panda(), settings);
  RestingArm arm(estimator);
  const robot::Payload payload = test_payload();
  arm.place(panda().home(), payload);
  estimator.reset(arm.data, Eigen::VectorXd::Zero(7));
  arm.ticks(static_cast<int>(settings.identify_time / kDt), 0.0);
  EXPECT_FALSE(estimator.identifying());
  const Eigen::VectorXd truth = payload_gravity(panda().home(), payload);
  EXPECT_LT((estimator.torque() - truth).norm(), 0.02 * truth.norm())
      << estimator.torque().transpose() << " vs " << truth.transpose();
}

TEST(GravityEstimator, LearnsAcrossPosesAndPredictsAnUnseenOne) {
  GravityEstimatorSettings settings;
  settings.friction_torque = 0.0;
  // The arm is placed at each pose at once, which the transient gate (rightly) takes for a jump of
  // the torque; a moving arm goes there continuously. The gate is tested on its own below.
  settings.transient_sigma = 1e9;
  GravityEstimator estimator(panda(), settings);
  RestingArm arm(estimator);
  const robot::Payload payload = test_payload();
  std::mt19937_64 rng(11);
  arm.place(panda().home(), payload);
  estimator.reset(arm.data, Eigen::VectorXd::Zero(7));
  arm.ticks(250, 0.0);  // the window at the start
  // Then poses visited in the constrained behaviour (weight 1 a tick, the observer settled).
  for (int pose = 0; pose < 6; ++pose) {
    arm.place(random_pose(rng), payload);
    arm.ticks(200, 0.0, false);  // the observer settles, nothing learned
    arm.ticks(100, 1.0, false);
    // An observation is learned learn_delay after it was made, once it persisted that long.
    arm.ticks(static_cast<int>(settings.learn_delay / kDt) + 1, 0.0, false);
  }
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = random_pose(rng);
    robot::RobotData data(panda());
    robot::update(panda(), data, q, Eigen::VectorXd::Zero(7));
    Eigen::MatrixXd Y(7, 28);
    estimator.regressor(data, Y);
    const Eigen::VectorXd predicted = Y * estimator.parameters();
    const Eigen::VectorXd truth = payload_gravity(q, payload);
    EXPECT_LT((predicted - truth).cwiseAbs().maxCoeff(), 0.1 * truth.cwiseAbs().maxCoeff() + 0.05)
        << "unseen pose " << trial << ": " << predicted.transpose() << " vs " << truth.transpose();
  }
}

TEST(GravityEstimator, AForceBuildingUpAtRestIsNotLearned) {
  GravityEstimator estimator(panda());
  RestingArm arm(estimator);
  arm.place(panda().home(), robot::Payload{});
  estimator.reset(arm.data, Eigen::VectorXd::Zero(7));
  arm.ticks(300, 0.0);
  const Eigen::VectorXd before = estimator.torque();
  // A person pulls up at the tool, the force growing by 1 N/s for 20 s, the arm held still.
  Eigen::MatrixXd J(6, 7);
  robot::frame_jacobian(panda(), arm.data, panda().tool_frame(), J);
  const Eigen::VectorXd tau0 = arm.tau;
  for (int k = 0; k < 20000; ++k) {
    const double force = 1.0 * k * kDt;
    arm.tau = tau0 - J.topRows<3>().transpose() * Eigen::Vector3d(0.0, 0.0, force);
    arm.ticks(1, 0.0);  // at rest: no travel, no weight
  }
  EXPECT_LT((estimator.torque() - before).cwiseAbs().maxCoeff(), 1e-12);
  // The observer saw it (it is not blind), the estimate did not take it.
  EXPECT_GT(estimator.residual().cwiseAbs().maxCoeff(), 5.0);
}

// learn_speed: a reference that barely moves (a reach settling, when a person grasps the tool at
// its end) gives no observation; the same pull is learned without it.
TEST(GravityEstimator, ASlowReferenceGivesNoObservationWithALearnSpeed) {
  const Eigen::VectorXd slow = Eigen::VectorXd::Constant(7, 0.05);  // rad/s, below 0.1
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  for (const double learn_speed : {0.1, 0.0}) {
    GravityEstimatorSettings settings;
    settings.learn_speed = learn_speed;
    GravityEstimator estimator(panda(), settings);
    EXPECT_GT(estimator.motion_weight(Eigen::VectorXd::Constant(7, 0.2), zero, kDt), 0.0);
    const double weight = estimator.motion_weight(slow, zero, kDt);
    RestingArm arm(estimator);
    arm.place(panda().home(), robot::Payload{});
    estimator.reset(arm.data, zero);
    arm.ticks(300, 0.0);
    const Eigen::VectorXd before = estimator.torque();
    // A person pulls up at the tool with 20 N (beyond the friction dead zone on joints 2 and 4).
    Eigen::MatrixXd J(6, 7);
    robot::frame_jacobian(panda(), arm.data, panda().tool_frame(), J);
    arm.tau -= J.topRows<3>().transpose() * Eigen::Vector3d(0.0, 0.0, 20.0);
    arm.ticks(2000, weight);
    const double change = (estimator.torque() - before).cwiseAbs().maxCoeff();
    if (learn_speed > 0.0) {
      EXPECT_EQ(weight, 0.0);
      EXPECT_LT(change, 1e-12);
    } else {
      EXPECT_GT(weight, 0.0);
      EXPECT_GT(change, 0.5);  // N·m: learned as gravity
    }
  }
}

// learn_delay: a bump at the tool while the reference moves (the soak's pushes, a person's tap) is
// never learned: the transient gate drops it, and without the gate the persistence test alone
// does (only what persisted over the delay is learned). Without the delay the same bump is
// learned as load. A load that stays is still learned, after the delay.
TEST(GravityEstimator, AShortBumpWhileMovingIsNotLearnedALoadThatStaysIs) {
  struct Case {
    double delay, sigma;
  };
  for (const Case c : {Case{0.15, 3.0}, Case{0.15, 1e9}, Case{0.0, 3.0}}) {
    GravityEstimatorSettings settings;
    settings.learn_delay = c.delay;
    settings.transient_sigma = c.sigma;
    GravityEstimator estimator(panda(), settings);
    RestingArm arm(estimator);
    arm.place(panda().home(), robot::Payload{});
    estimator.reset(arm.data, Eigen::VectorXd::Zero(7));
    arm.ticks(300, 0.0);  // the window
    const Eigen::VectorXd before = estimator.torque();
    Eigen::MatrixXd J(6, 7);
    robot::frame_jacobian(panda(), arm.data, panda().tool_frame(), J);
    const Eigen::VectorXd tau0 = arm.tau;
    // 30 N sideways, half-sine over 0.1 s, the reference moving at 1 rad/s (0.02 a tick).
    const double weight = 0.02;
    for (int k = 0; k < 100; ++k) {
      const double force = 30.0 * std::sin(M_PI * k / 100.0);
      arm.tau = tau0 - J.topRows<3>().transpose() * Eigen::Vector3d(0.0, force, 0.0);
      arm.ticks(1, weight, false);
    }
    arm.tau = tau0;
    arm.ticks(1500, weight, false);  // past the gate's hold (freeze_time)
    const double change = (estimator.torque() - before).cwiseAbs().maxCoeff();
    if (c.delay > 0.0) {
      EXPECT_LT(change, 1e-9) << "delay " << c.delay << " sigma " << c.sigma;
    } else {
      EXPECT_GT(change, 0.5);  // the same bump, learned at once
    }
    if (c.delay == 0.0 || c.sigma > 1e6) continue;
    // A payload that stays (the arm keeps moving): learned after the gate's hold and the delay.
    const robot::Payload payload = test_payload();
    arm.place(panda().home(), payload);
    arm.ticks(8000, weight, false);
    const Eigen::VectorXd truth = payload_gravity(panda().home(), payload);
    EXPECT_GT(estimator.transients(), 0);
    EXPECT_LT((estimator.torque() - truth).cwiseAbs().maxCoeff(),
              0.1 * truth.cwiseAbs().maxCoeff() + settings.friction_torque)
        << estimator.torque().transpose() << " vs " << truth.transpose();
  }
}

TEST(GravityEstimator, TheCompensationIsBounded) {
  GravityEstimatorSettings settings;
  GravityEstimator estimator(panda(), settings);
  RestingArm arm(estimator);
  robot::Payload huge;
  huge.mass = 60.0;
  arm.place(panda().home(), huge);
  estimator.reset(arm.data, Eigen::VectorXd::Zero(7));
  arm.ticks(500, 0.0);
  const Eigen::VectorXd bound = settings.limit_fraction * panda().limits().tau_max;
  EXPECT_TRUE((estimator.torque().cwiseAbs().array() <= bound.array() + 1e-12).all());
  EXPECT_GT(estimator.torque().cwiseAbs().maxCoeff(), 0.99 * bound.maxCoeff());  // it saturated
}

TEST(GravityEstimator, BadSettingsAreRefused) {
  GravityEstimatorSettings settings;
  EXPECT_TRUE(settings.valid());
  settings.learn_distance = 0.0;
  EXPECT_FALSE(settings.valid());
  settings = {};
  settings.observer_gain = std::nan("");
  EXPECT_FALSE(settings.valid());
  settings = {};
  settings.learn_speed = -0.1;
  EXPECT_FALSE(settings.valid());
  settings = {};
  settings.learn_delay = 1.5;  // beyond kMaxLearnDelay: the delay line would hold 1500 ticks
  EXPECT_FALSE(settings.valid());
  settings = {};
  settings.transient_sigma = 0.0;
  EXPECT_FALSE(settings.valid());
  ControllerSettings controller;
  controller.gravity_estimate.noise = -1.0;
  EXPECT_THROW(Controller(panda(), make_default_stack(panda(), {}), controller),
               std::invalid_argument);
}

TEST(GravityEstimator, UpdateNeverAllocates) {
  GravityEstimator estimator(panda());
  RestingArm arm(estimator);
  arm.place(panda().home(), test_payload());
  estimator.reset(arm.data, Eigen::VectorXd::Zero(7));
  arm.ticks(1, 0.0);
  const test_support::AllocationCounts before = test_support::allocation_counts();
  Eigen::internal::set_is_malloc_allowed(false);
  arm.ticks(300, 0.0);         // the window (forgetting)
  arm.ticks(100, 1.0, false);  // motion learning
  arm.ticks(200, 0.0, false);  // frozen (the delayed observations learned meanwhile)
  arm.tau(1) += 20.0;          // a jump: the transient gate
  arm.ticks(300, 1.0, false);
  Eigen::internal::set_is_malloc_allowed(true);
  const test_support::AllocationCounts used = test_support::allocation_counts() - before;
  EXPECT_EQ(used.cpp, 0);
  EXPECT_EQ(used.c, 0);
}

}  // namespace
}  // namespace ahqp::controller
