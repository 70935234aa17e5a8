// Closed-loop kinematic runs of the whole controller on the Panda (no physics).
#include "panda_fixture.hpp"

#include <ahqp/tasks/clik_task.hpp>
#include <ahqp/tasks/posture_task.hpp>
#include <ahqp/tasks/so3.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ahqp::controller {
namespace {

using testing::home_orientation_at;
using testing::KinematicLoop;
using testing::panda;

// Fails the test on a tick that latched the safe state, naming the status and the tick.
#define ASSERT_NO_FAULT(step, k)                                                 \
  do {                                                                           \
    const TickStatus status_ = (step);                                           \
    ASSERT_FALSE(is_fault(status_)) << to_string(status_) << " at tick " << (k); \
  } while (0)

tasks::TargetTask& target_of(Controller& controller, const DefaultStackIds& ids) {
  return static_cast<tasks::TargetTask&>(controller.stack().task(ids.target));
}

TEST(ClosedLoop, ClikConvergesToAReachableTarget) {
  for (int m : {6, 3}) {
    DefaultStackOptions options;
    options.m = m;
    DefaultStackIds ids;
    Controller controller(panda(), make_default_stack(panda(), options, &ids),
                          testing::kinematic_settings());
    KinematicLoop loop(controller);
    const Eigen::Isometry3d X_t = home_orientation_at({0.5, 0.15, 0.35});
    target_of(controller, ids).set_target(X_t);
    for (int k = 0; k < 5000; ++k) ASSERT_NO_FAULT(loop.step(), k);
    const ControllerData& data = controller.data();
    const tasks::Vector6d e = tasks::pose_error(X_t, data.context.X_Wa);
    EXPECT_LT(e.head<3>().norm(), 1e-4) << "m = " << m;
    if (m == 6) {
      EXPECT_LT(e.tail<3>().norm(), 1e-3);
    }
    EXPECT_LT((data.X_Wd.translation() - X_t.translation()).norm(), 1e-4);
  }
}

TEST(ClosedLoop, TargetOutsideTheBoxStopsTheReferenceOnTheBox) {
  DefaultStackOptions options;
  options.cartesian_limits = default_cartesian_limits(panda());
  options.cartesian_limits->p_max.x() = 0.6;
  DefaultStackIds ids;
  Controller controller(panda(), make_default_stack(panda(), options, &ids),
                        testing::kinematic_settings());
  KinematicLoop loop(controller);
  target_of(controller, ids).set_target(home_orientation_at({0.75, 0.0, 0.4}));
  double x_max = -1.0;
  for (int k = 0; k < 5000; ++k) {
    ASSERT_NO_FAULT(loop.step(), k);
    x_max = std::max(x_max, controller.data().X_Wd.translation().x());
  }
  EXPECT_LE(x_max, 0.6 + 1e-9);
  EXPECT_NEAR(controller.data().X_Wd.translation().x(), 0.6, 1e-4);
  EXPECT_NEAR(controller.data().X_Wd.translation().z(), 0.4, 1e-3);
}

// Largest relative excess of the commanded references and of the inverse-dynamics torque of the
// reference motion over the Panda's limits during a run (0 when none is exceeded).
struct LimitMonitor {
  explicit LimitMonitor(double torque_scale_in)
      : data(panda()), torque_scale(torque_scale_in), tau(7), ddq_prev(Eigen::VectorXd::Zero(7)) {}
  void check(const ControllerData& d, const Eigen::VectorXd& q_meas,
             const Eigen::VectorXd& dq_meas) {
    const robot::JointLimits& limits = panda().limits();
    robot::update(panda(), data, q_meas, dq_meas);
    // The torque at zero acceleration (gravity and Coriolis): above the limit no motion helps.
    robot::inverse_dynamics(panda(), data, Eigen::VectorXd::Zero(7), tau);
    for (int i = 0; i < 7; ++i) {
      bias_ratio = std::max(bias_ratio, std::abs(tau(i)) / (torque_scale * limits.tau_max(i)));
    }
    robot::inverse_dynamics(panda(), data, d.ddq_d, tau);
    for (int i = 0; i < 7; ++i) {
      excess = std::max({excess, (d.q_d(i) - limits.q_max(i)) / std::abs(limits.q_max(i)),
                         (limits.q_min(i) - d.q_d(i)) / std::abs(limits.q_min(i)),
                         std::abs(d.dq_d(i)) / limits.dq_max(i) - 1.0,
                         std::abs(d.ddq_d(i)) / limits.ddq_max(i) - 1.0,
                         std::abs(d.ddq_d(i) - ddq_prev(i)) / 1e-3 / limits.dddq_max(i) - 1.0,
                         std::abs(tau(i)) / (torque_scale * limits.tau_max(i)) - 1.0});
      jerk_ratio =
          std::max(jerk_ratio, std::abs(d.ddq_d(i) - ddq_prev(i)) / 1e-3 / limits.dddq_max(i));
      position_reach = std::max(position_reach, std::max(d.q_d(i) - limits.q_max(i) + 0.05,
                                                         limits.q_min(i) + 0.05 - d.q_d(i)));
      speed_ratio = std::max(speed_ratio, std::abs(d.dq_d(i)) / limits.dq_max(i));
      torque_ratio = std::max(torque_ratio, std::abs(tau(i)) / (torque_scale * limits.tau_max(i)));
      torque_bound_ticks += std::abs(tau(i)) > (1.0 - 1e-6) * torque_scale * limits.tau_max(i);
    }
    ddq_prev = d.ddq_d;
  }
  robot::RobotData data;
  double torque_scale;
  Eigen::VectorXd tau, ddq_prev;
  double excess = -1.0, position_reach = -1.0, speed_ratio = 0.0, torque_ratio = 0.0;
  double jerk_ratio = 0.0, bias_ratio = 0.0;
  long torque_bound_ticks = 0;  ///< joint-ticks with |τ_i| on its (scaled) limit
};

// The 10 s drive: a posture reference far outside the joint ranges with a high gain, and targets
// that jump across the workspace every 1.5 s, so that the joints run into their position,
// velocity, acceleration and jerk limits and the reference motion into the torque limit (19),
// with τ_max scaled by `torque_scale` (the rows off when `torque_rows` is false).
DefaultStackOptions drive_options() {
  DefaultStackOptions options;
  options.posture_gain = 50.0;
  options.target.max_linear_speed = 3.0;
  options.target.smoothing_time = 0.0;
  options.target.K_t = 50.0;
  // The pieces that keep the reference below what the impedance would drive the measured arm
  // past (0.98 q̇_max, 0.95 τ_max) are off: the drive is about the robot's limits themselves.
  options.joint_limits.lag_speed_fraction = 0.0;
  options.joint_limits.impedance_torque_fraction = 0.0;
  return options;
}

// The posture reference of the drive, far outside every joint's range.
void aim_posture_far(Controller& controller, const DefaultStackIds& ids) {
  Eigen::VectorXd q_far(7);
  q_far << 4.0, 3.0, -4.0, 1.0, 4.0, 5.0, -4.0;
  static_cast<tasks::PostureTask&>(controller.stack().task(ids.posture)).set_reference(q_far);
}

LimitMonitor drive_into_the_limits(double torque_scale, bool torque_rows, long* hard_ticks) {
  DefaultStackOptions options = drive_options();
  options.torque_scale = torque_scale;
  options.torque_limits = torque_rows;
  DefaultStackIds ids;
  Controller controller(panda(), make_default_stack(panda(), options, &ids),
                        testing::kinematic_settings());
  aim_posture_far(controller, ids);
  KinematicLoop loop(controller);
  LimitMonitor monitor(torque_scale);
  const Eigen::Vector3d targets[] = {{0.8, 0.4, 0.8}, {0.2, -0.5, 0.1}, {0.7, -0.3, 0.9}};
  for (int k = 0; k < 10000; ++k) {
    if (k % 1500 == 0)
      target_of(controller, ids).set_target(home_orientation_at(targets[k / 1500 % 3]));
    const Eigen::VectorXd q_meas = loop.q, dq_meas = loop.dq;
    const TickStatus status = loop.step();
    EXPECT_FALSE(is_fault(status)) << to_string(status) << " at tick " << k;
    if (is_fault(status)) break;
    monitor.check(controller.data(), q_meas, dq_meas);
  }
  *hard_ticks = controller.data().active_inequality_ticks;
  return monitor;
}

TEST(ClosedLoop, TenSecondsDrivenIntoTheLimitsNeverExceedsOne) {
  // With the Panda's τ_max and with 0.7 τ_max: the largest gravity and Coriolis torque of the
  // drive is 0.57 τ_max, so 0.7 leaves a motion that holds every limit, and the torque rows bind.
  for (double torque_scale : {1.0, 0.7}) {
    long hard_ticks = 0;
    const LimitMonitor monitor = drive_into_the_limits(torque_scale, true, &hard_ticks);
    EXPECT_LE(monitor.excess, 1e-9) << "torque scale " << torque_scale;
    // Not vacuous: some joint came within 0.05 rad of a position limit, ran at full speed, and
    // changed its acceleration at the jerk limit; the torque rows bound the reference motion.
    EXPECT_GT(monitor.position_reach, 0.0);
    EXPECT_GT(monitor.speed_ratio, 0.99);
    EXPECT_GT(monitor.jerk_ratio, 0.99);
    EXPECT_GT(monitor.torque_ratio, 0.99);
    EXPECT_GT(monitor.torque_bound_ticks, torque_scale < 1.0 ? 100 : 0) << torque_scale;
    EXPECT_LT(monitor.bias_ratio, 1.0) << "torque scale " << torque_scale;
    EXPECT_GT(hard_ticks, 1000);
  }
  // Without the torque rows the same drive exceeds 0.7 τ_max: they are what keeps it.
  long hard_ticks = 0;
  EXPECT_GT(drive_into_the_limits(0.7, false, &hard_ticks).torque_ratio, 1.05);
}

TEST(ClosedLoop, TransitionsAreSmoothByTheFadeAlone) {
  // Acceleration and jerk constraints off (joints and x_d): only the fade keeps q̇_d continuous.
  DefaultStackOptions options;
  options.joint_limits.acceleration = false;
  options.joint_limits.jerk = false;
  options.cartesian_limits = default_cartesian_limits(panda());
  options.cartesian_limits->acceleration = false;
  // (19) bounds the reference acceleration through the dynamics: off too, so it cannot do the
  // smoothing in the fade's place.
  options.torque_limits = false;
  options.target.smoothing_time = 0.5;
  DefaultStackIds ids;
  Controller controller(panda(), make_default_stack(panda(), options, &ids),
                        testing::kinematic_settings());
  KinematicLoop loop(controller);
  Stack& stack = controller.stack();
  target_of(controller, ids).set_target(home_orientation_at({0.55, 0.2, 0.3}));
  const robot::JointLimits& limits = panda().limits();
  Eigen::VectorXd dq_prev = loop.dq;
  double worst = 0.0;
  int transitions = 0;
  // The requested problem's solve continues from the levels above the changed one, which the
  // solve of the problem in use kept: it must give what a solve of its own gives.
  solver::HlspSolver own(controller.problem().capacity());
  double worst_resumed = 0.0;
  int resumed = 0;
  for (int k = 0; k < 6000; ++k) {
    switch (k) {
      case 400:  // mid-motion: the free behaviour's swap
        stack.swap(ids.target, ids.yield);
        break;
      case 1200:  // back, re-anchored where x_d is
        target_of(controller, ids).reset_target(controller.data().X_Wd);
        stack.swap(ids.yield, ids.target);
        break;
      case 1300:
        target_of(controller, ids).set_target(home_orientation_at({0.4, -0.2, 0.5}));
        break;
      case 1800:  // remove the posture task mid-motion, then insert it again
        stack.remove(ids.posture);
        break;
      case 2600:
        stack.insert(ids.posture, stack.find_level("posture"));
        break;
      case 3400:  // move the posture task up into the target's level, then back
        stack.move(ids.posture, stack.find_level("target"));
        break;
      case 4200:
        stack.move(ids.posture, stack.find_level("posture"));
        break;
      default:
        break;
    }
    ASSERT_NO_FAULT(loop.step(), k);
    transitions += controller.data().in_transition ? 1 : 0;
    if (controller.data().in_transition) {
      resumed += controller.data().shared_levels == stack.first_changed_level() ? 1 : 0;
      const Eigen::VectorXd& x = own.solve(controller.requested_problem()).x;
      worst_resumed = std::max(
          worst_resumed, (controller.requested_result().x - x).norm() / std::max(1.0, x.norm()));
    }
    for (int i = 0; i < 7; ++i) {
      worst = std::max(worst, std::abs(loop.dq(i) - dq_prev(i)) / (limits.ddq_max(i) * 1e-3));
    }
    dq_prev = loop.dq;
  }
  EXPECT_LE(worst, 1.0);
  EXPECT_GT(transitions, 5 * 400);  // every edit above faded
  EXPECT_EQ(resumed, transitions);  // the levels above each change were solved once
  EXPECT_LT(worst_resumed, 1e-9);
  EXPECT_EQ(controller.data().rate_limited_ticks, 0);
  EXPECT_EQ(controller.data().tau_saturated_ticks, 0);
}

struct Injection {
  const char* what;
  TickStatus expected;
};

TEST(ClosedLoop, NonFiniteInputsLatchTheSafeStateWithinTheSameTick) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {nan, inf, -inf}) {
    for (int where = 0; where < 5; ++where) {
      DefaultStackIds ids;
      Controller controller(panda(), make_default_stack(panda(), {}, &ids),
                            testing::kinematic_settings());
      KinematicLoop loop(controller);
      target_of(controller, ids).set_target(home_orientation_at({0.5, 0.1, 0.4}));
      for (int k = 0; k < 300; ++k) ASSERT_NO_FAULT(loop.step(), k);
      const Eigen::VectorXd q_d_before = controller.data().q_d;
      const Eigen::VectorXd dq_d_before = controller.data().dq_d;
      const Eigen::VectorXd ddq_d_before = controller.data().ddq_d;
      Eigen::VectorXd q = loop.q, dq = loop.dq;
      TickStatus expected = TickStatus::kNonFiniteMeasurement;
      switch (where) {
        case 0:
          q(3) = bad;
          break;
        case 1:
          dq(5) = bad;
          break;
        case 2: {  // a target
          Eigen::Isometry3d X = home_orientation_at({0.5, 0.1, 0.4});
          X.translation().y() = bad;
          target_of(controller, ids).reset_target(X);
          expected = TickStatus::kSolverFailed;
          break;
        }
        case 3: {  // a task gain
          auto& clik = static_cast<tasks::ClikTask&>(controller.stack().task(ids.clik));
          tasks::Vector6d K = clik.K_p();
          K(2) = bad;
          clik.set_K_p(K);
          expected = TickStatus::kSolverFailed;
          break;
        }
        case 4:  // an impedance gain
          controller.tunable().K_qp(1) = bad;
          expected = TickStatus::kNonFiniteCommand;
          break;
      }
      EXPECT_EQ(controller.tick(q, dq), expected) << "case " << where << " value " << bad;
      const ControllerData& data = controller.data();
      EXPECT_TRUE(data.safe_state);
      EXPECT_TRUE(data.tau.allFinite());
      // The latch tick is the first step of the braking: from the last good tick's q̇_d, within
      // the acceleration and jerk limits, with q_d integrated.
      const robot::JointLimits& limits = panda().limits();
      for (int i = 0; i < 7; ++i) {
        const double ddq = (data.dq_d(i) - dq_d_before(i)) / 1e-3;
        EXPECT_LE(std::abs(ddq), limits.ddq_max(i)) << "case " << where << " joint " << i;
        EXPECT_LE(std::abs(ddq - ddq_d_before(i)) / 1e-3, limits.dddq_max(i)) << "joint " << i;
        EXPECT_LE(std::abs(data.dq_d(i)), std::abs(dq_d_before(i)) + 1e-12) << "joint " << i;
      }
      EXPECT_LT((data.q_d - (q_d_before + data.dq_d * 1e-3)).norm(), 1e-12);
      // Held on the next ticks, with finite torques within the limits.
      if (where == 4) controller.tunable().K_qp(1) = 600.0;
      EXPECT_EQ(controller.tick(loop.q, loop.dq), TickStatus::kSafeStateHeld);
      EXPECT_TRUE(controller.data().tau.allFinite());
      EXPECT_LE((controller.data().tau.cwiseAbs() - panda().limits().tau_max).maxCoeff(), 0.0);
    }
  }
}

TEST(ClosedLoop, SafeStateBrakesWithinTheAccelerationAndJerkLimitsThenHolds) {
  // The drive of the limits test, a NaN in q̇ at different moments of it: from the latch on, q̇_d
  // brakes to 0 within q̈_max and q⃛_max (finite differences of the references, as the limit
  // checker takes them), q_d is the integral of q̇_d and stays in its range, then both hold.
  const robot::JointLimits& limits = panda().limits();
  for (int latch : {150, 400, 900}) {
    DefaultStackIds ids;
    Controller controller(panda(), make_default_stack(panda(), drive_options(), &ids),
                          testing::kinematic_settings());
    aim_posture_far(controller, ids);
    target_of(controller, ids).set_target(home_orientation_at({0.2, -0.5, 0.1}));
    KinematicLoop loop(controller);
    for (int k = 0; k < latch; ++k) ASSERT_NO_FAULT(loop.step(), k);
    Eigen::VectorXd q_d = controller.data().q_d, dq_d = controller.data().dq_d;
    Eigen::VectorXd ddq_d = controller.data().ddq_d;
    const double speed_at_latch = dq_d.cwiseAbs().maxCoeff();
    Eigen::VectorXd dq_bad = loop.dq;
    dq_bad(2) = std::numeric_limits<double>::quiet_NaN();
    int stopped_at = -1;
    for (int k = 0; k < 1000; ++k) {
      const TickStatus status = k == 0 ? controller.tick(loop.q, dq_bad) : loop.step();
      if (k == 0) {
        EXPECT_EQ(status, TickStatus::kNonFiniteMeasurement);
        loop.q = controller.data().q_d;
        loop.dq = controller.data().dq_d;
      } else {
        EXPECT_EQ(status, TickStatus::kSafeStateHeld);
      }
      const ControllerData& d = controller.data();
      for (int i = 0; i < 7; ++i) {
        const double ddq = (d.dq_d(i) - dq_d(i)) / 1e-3;
        ASSERT_LE(std::abs(ddq), limits.ddq_max(i)) << "latch " << latch << " +" << k << " j" << i;
        ASSERT_LE(std::abs(ddq - ddq_d(i)) / 1e-3, limits.dddq_max(i) * (1 + 1e-9))
            << "latch " << latch << " +" << k << " joint " << i;
        ASSERT_NEAR(d.q_d(i), q_d(i) + d.dq_d(i) * 1e-3, 1e-12);
        ASSERT_LE(d.q_d(i), limits.q_max(i));
        ASSERT_GE(d.q_d(i), limits.q_min(i));
      }
      if (stopped_at < 0 && d.dq_d.isZero(0.0) && d.ddq_d.isZero(0.0)) stopped_at = k;
      if (stopped_at >= 0) {
        EXPECT_TRUE(d.dq_d.isZero(0.0)) << "moves again at +" << k;
      }
      q_d = d.q_d;
      dq_d = d.dq_d;
      ddq_d = d.ddq_d;
      ASSERT_TRUE(d.tau.allFinite());
    }
    // Moving at the latch (not vacuous), at rest well within the 1 s: v/q̈_max + ramps < 0.5 s.
    EXPECT_GT(speed_at_latch, 0.5) << "latch " << latch;
    EXPECT_GE(stopped_at, 1) << "latch " << latch;
    EXPECT_LT(stopped_at, 500) << "latch " << latch;
  }
}

TEST(ClosedLoop, OutOfRangeMeasurementBrakesAndAWrongSizeLatches) {
  Controller controller(panda(), make_default_stack(panda()), testing::kinematic_settings());
  KinematicLoop loop(controller);
  for (int k = 0; k < 10; ++k) loop.step();
  Eigen::VectorXd q = loop.q;
  q(0) = panda().limits().q_max(0) + 0.5;
  // Beyond the range: the arm was pushed there, the braking mode (not latched) takes it.
  EXPECT_EQ(controller.tick(q, loop.dq), TickStatus::kBraking);
  EXPECT_TRUE(controller.data().braking);
  EXPECT_FALSE(controller.data().safe_state);
  controller.reset(loop.q, loop.dq);
  EXPECT_FALSE(controller.data().braking);
  EXPECT_EQ(controller.tick(loop.q, loop.dq), TickStatus::kOk);
  // A measurement of the wrong size latches the safe state, never read out of bounds.
  const Eigen::VectorXd short_q = loop.q.head(6);
  EXPECT_EQ(controller.tick(short_q, loop.dq), TickStatus::kMeasurementOutOfRange);
  EXPECT_TRUE(controller.data().safe_state);
  EXPECT_TRUE(controller.data().tau.allFinite());
}

TEST(ClosedLoop, ClassicalLayoutTracksAnExternalReference) {
  DefaultStackOptions options;
  options.layout = tasks::Layout::kClassical;
  Controller controller(panda(), make_default_stack(panda(), options),
                        testing::kinematic_settings());
  KinematicLoop loop(controller);
  const Eigen::Isometry3d X_0 = controller.data().X_Wd;
  // A straight line at constant speed 0.1 m/s along y, given with its velocity.
  tasks::Vector6d v = tasks::Vector6d::Zero();
  v(1) = 0.1;
  for (int k = 0; k < 2000; ++k) {
    Eigen::Isometry3d X = X_0;
    X.translation().y() += 0.1 * (k + 1) * 1e-3;
    ASSERT_EQ(controller.set_cartesian_reference(X, v), ControllerError::kNone);
    ASSERT_NO_FAULT(loop.step(), k);
  }
  const Eigen::Isometry3d& X_a = controller.data().context.X_Wa;
  EXPECT_NEAR(X_a.translation().y() - X_0.translation().y(), 0.2, 2e-3);
}

}  // namespace
}  // namespace ahqp::controller
