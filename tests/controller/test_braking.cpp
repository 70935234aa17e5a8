// The braking mode and the safe state, kinematically (no physics: the measurement is made up by
// the test): every tick's torque is computed from that tick's measurement, never repeated, and
// stays within the torque and torque-rate limits; the braking mode returns to the constrained
// behaviour by itself, a frozen sensor latches. Also: start states outside the joint ranges or the
// Cartesian box are brought inside without a commanded limit being exceeded.
#include "panda_fixture.hpp"

#include <ahqp/analysis/limit_checker.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace ahqp::controller {
namespace {

using testing::KinematicLoop;
using testing::panda;

// g(q) − K_brake q̇, the braking law, computed from the model independently of the controller.
Eigen::VectorXd braking_torque(const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                               const Eigen::VectorXd& damping) {
  robot::RobotData data(panda());
  robot::update(panda(), data, q, dq);
  return robot::gravity(data) - damping.cwiseProduct(dq);
}

void expect_within_torque_limits(const ControllerData& d, const Eigen::VectorXd& tau_prev,
                                 int tick) {
  const robot::JointLimits& limits = panda().limits();
  for (int i = 0; i < 7; ++i) {
    ASSERT_LE(std::abs(d.tau(i)), limits.tau_max(i) * (1 + 1e-12)) << "tick " << tick;
    ASSERT_LE(std::abs(d.tau(i) - tau_prev(i)), limits.dtau_max(i) * 1e-3 * (1 + 1e-9))
        << "tick " << tick << " joint " << i;
  }
}

TEST(Braking, PushedBeyondTheSpeedRangeBrakesFromEachFreshMeasurementThenReturns) {
  Controller controller(panda(), make_default_stack(panda()), testing::kinematic_settings());
  KinematicLoop loop(controller);
  for (int k = 0; k < 100; ++k) loop.step();
  const robot::JointLimits& limits = panda().limits();
  const Eigen::VectorXd K_brake = controller.settings().K_brake;
  ASSERT_EQ(K_brake.size(), 7);
  // The arm was hit: joints 1 and 6 at 2.5 and −2.2 times their speed limit, decaying with a time
  // constant of 60 ms (what the damping of a real arm would do), the positions integrating it.
  Eigen::VectorXd q = loop.q, dq = Eigen::VectorXd::Zero(7);
  dq(0) = 2.5 * limits.dq_max(0);
  dq(5) = -2.2 * limits.dq_max(5);
  Eigen::VectorXd tau_prev = controller.data().tau;
  int braking = 0, returned_at = -1, caught_at = -1;
  for (int k = 0; k < 3000 && returned_at < 0; ++k) {
    q += dq * 1e-3;
    const TickStatus status = controller.tick(q, dq);
    const ControllerData& d = controller.data();
    ASSERT_FALSE(d.safe_state) << "tick " << k << ": " << to_string(status);
    ASSERT_TRUE(d.tau.allFinite());
    expect_within_torque_limits(d, tau_prev, k);
    if (status == TickStatus::kBraking) {
      ++braking;
      ASSERT_TRUE(d.braking);
      // The torque of this tick's measurement (before the output stage), never an old one; once
      // the arm is slow (every speed at most brake_catch_fraction q̇_max), plus the spring that
      // holds it where it slowed.
      Eigen::VectorXd expected = braking_torque(q, dq, K_brake);
      if (d.brake_caught) {
        if (caught_at < 0) {
          caught_at = k;
          for (int i = 0; i < 7; ++i) {
            ASSERT_LE(std::abs(dq(i)), 0.25 * limits.dq_max(i)) << "caught while fast, tick " << k;
          }
          ASSERT_LE((d.q_catch - q).cwiseAbs().maxCoeff(), 1e-3) << "caught away from the arm";
        }
        expected += controller.settings().K_qp.cwiseProduct(d.q_catch - d.context.q);
      } else {
        ASSERT_LT(caught_at, 0) << "released at tick " << k << " without a new push";
      }
      ASSERT_LE((d.tau_unlimited - expected).cwiseAbs().maxCoeff(), 1e-9) << "tick " << k;
      // The references brake to rest within their limits.
      for (int i = 0; i < 7; ++i) {
        ASSERT_LE(std::abs(d.dq_d(i)), limits.dq_max(i));
        ASSERT_LE(std::abs(d.ddq_d(i)), limits.ddq_max(i));
        ASSERT_LE(d.q_d(i), limits.q_max(i));
        ASSERT_GE(d.q_d(i), limits.q_min(i));
      }
    } else {
      ASSERT_EQ(status, TickStatus::kOk) << "tick " << k;
      returned_at = k;
    }
    tau_prev = d.tau;
    dq *= std::exp(-1e-3 / 0.06);
  }
  EXPECT_GT(braking, 100);
  EXPECT_GT(caught_at, 0) << "the slow arm was never caught";
  ASSERT_GE(returned_at, 0) << "never left the braking mode";
  const ControllerData& d = controller.data();
  EXPECT_EQ(d.braking_entries, 1);
  EXPECT_EQ(d.braking_exits, 1);
  EXPECT_FALSE(d.braking);
  EXPECT_EQ(d.behaviour, Behaviour::kConstrained);
  // Re-anchored where the arm came to rest: q_d next to the measured q (one tick of motion).
  EXPECT_LT((d.q_d - q).cwiseAbs().maxCoeff(), 1e-3);
  // It left only once at rest: the made-up speed had decayed below the rest speed by then.
  EXPECT_LT(dq.cwiseAbs().maxCoeff(), controller.settings().rest_speed);
  // And the controller works again: the measured state is its reference, no fault.
  loop.q = d.q_d;
  loop.dq = d.dq_d;
  for (int k = 0; k < 500; ++k) ASSERT_EQ(loop.step(), TickStatus::kOk) << "after return +" << k;
}

TEST(Braking, AtRestBeyondTheRangeStaysBrakedUntilMovedBack) {
  Controller controller(panda(), make_default_stack(panda()), testing::kinematic_settings());
  KinematicLoop loop(controller);
  for (int k = 0; k < 50; ++k) loop.step();
  const robot::JointLimits& limits = panda().limits();
  Eigen::VectorXd q = loop.q;
  const Eigen::VectorXd dq = Eigen::VectorXd::Zero(7);
  q(3) = limits.q_max(3) + 0.3;  // beyond the range and its 0.1 rad margin
  Eigen::VectorXd tau_prev = controller.data().tau;
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(controller.tick(q, dq), TickStatus::kBraking) << "tick " << k;
    expect_within_torque_limits(controller.data(), tau_prev, k);
    tau_prev = controller.data().tau;
  }
  // At rest: the braking torque is gravity compensation at the measured pose.
  EXPECT_LE((controller.data().tau - braking_torque(q, dq, controller.settings().K_brake)).norm(),
            1e-9);
  EXPECT_FALSE(controller.data().safe_state);
  // Moved back to within the margin by hand: the mode ends after rest_ticks, q_d inside the range.
  q(3) = limits.q_max(3) + 0.05;
  int returned_at = -1;
  for (int k = 0; k < 200 && returned_at < 0; ++k) {
    if (controller.tick(q, dq) == TickStatus::kOk) returned_at = k;
  }
  ASSERT_GE(returned_at, controller.settings().rest_ticks);
  EXPECT_LE(controller.data().q_d(3), limits.q_max(3));
}

TEST(Braking, AFrozenSensorLatchesTheSafeStateAndRepeatsNoTorque) {
  DefaultStackIds ids;
  Controller controller(panda(), make_default_stack(panda(), {}, &ids),
                        testing::kinematic_settings());
  KinematicLoop loop(controller);
  static_cast<tasks::TargetTask&>(controller.stack().task(ids.target))
      .set_target(testing::home_orientation_at({0.5, 0.25, 0.4}));
  for (int k = 0; k < 400; ++k) ASSERT_EQ(loop.step(), TickStatus::kOk);
  ASSERT_GT(loop.dq.cwiseAbs().maxCoeff(), 0.1);  // moving
  const Eigen::VectorXd q_frozen = loop.q, dq_frozen = loop.dq;
  const int bridged = controller.settings().max_bridged_ticks;
  ASSERT_EQ(controller.tick(q_frozen, dq_frozen), TickStatus::kOk);  // the last fresh one
  for (int k = 1; k <= bridged; ++k) {
    ASSERT_EQ(controller.tick(q_frozen, dq_frozen), TickStatus::kOk) << "repeat " << k;
  }
  EXPECT_EQ(controller.tick(q_frozen, dq_frozen), TickStatus::kFrozenMeasurement);
  EXPECT_TRUE(controller.data().safe_state);
  // While the sensor stays frozen the command is gravity at the last usable pose, reached within
  // the rate limit: no spring or damper term computed from a state that no longer updates.
  Eigen::VectorXd tau_prev = controller.data().tau;
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(controller.tick(q_frozen, dq_frozen), TickStatus::kSafeStateHeld);
    expect_within_torque_limits(controller.data(), tau_prev, k);
    tau_prev = controller.data().tau;
  }
  const Eigen::VectorXd g_last =
      braking_torque(controller.data().q_valid, Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(7));
  EXPECT_LE((controller.data().tau - g_last).cwiseAbs().maxCoeff(), 1e-9);
  // A fresh measurement again: the safe state damps the arm from it (it changes the torque).
  Eigen::VectorXd dq = dq_frozen;
  ASSERT_EQ(controller.tick(q_frozen + dq * 1e-3, dq), TickStatus::kSafeStateHeld);
  EXPECT_GT((controller.data().tau_unlimited - g_last).cwiseAbs().maxCoeff(), 1e-3);
}

// Logs a kinematic run for the limit checker.
struct Recorder {
  void add(const ControllerData& d) {
    analysis::RunLogSample s;
    s.t = static_cast<double>(log.samples.size()) * 1e-3;
    s.q = d.context.q;
    s.dq = d.context.dq;
    s.q_d = d.q_d;
    s.dq_d = d.dq_d;
    s.tau = d.tau;
    s.xdot_d = d.xdot_d;
    s.status = std::string(to_string(d.status));
    if (d.saturated) s.status += "+tau_saturated";
    if (d.rate_limited) s.status += "+rate_limited";
    log.samples.push_back(s);
  }
  analysis::RunLog log{7, {}};
};

TEST(StartState, OutsideTheJointRangesIsBroughtInsideWithinTheLimits) {
  Controller controller(panda(), make_default_stack(panda()), testing::kinematic_settings());
  const robot::JointLimits& limits = panda().limits();
  Eigen::VectorXd q0 = panda().home();
  q0(0) = limits.q_max(0) + 0.05;  // inside the 0.1 rad plausibility margin
  q0(6) = limits.q_min(6) - 0.08;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  controller.reset(q0, zero);
  EXPECT_LE(controller.data().q_d(0), limits.q_max(0));
  EXPECT_GE(controller.data().q_d(6), limits.q_min(6));
  // The arm follows its reference with a first-order lag (what the impedance does, roughly).
  Eigen::VectorXd q = q0, dq = zero;
  Recorder recorder;
  for (int k = 0; k < 2000; ++k) {
    ASSERT_FALSE(is_fault(controller.tick(q, dq))) << "tick " << k;
    const ControllerData& d = controller.data();
    recorder.add(d);
    dq = (d.q_d - q) / 0.05 + d.dq_d;
    q += dq * 1e-3;
  }
  const analysis::LimitCheckReport report = analysis::check_limits(recorder.log, limits);
  EXPECT_EQ(report.violation_count, 0)
      << (report.violations.empty() ? "" : report.violations[0].quantity);
  EXPECT_LE(q(0), limits.q_max(0) + 1e-3);
  EXPECT_GE(q(6), limits.q_min(6) - 1e-3);
}

TEST(StartState, OutsideTheBoxIsBroughtInsideWithinTheLimits) {
  DefaultStackOptions options;
  options.cartesian_limits = default_cartesian_limits(panda());
  // A box whose +x face lies 0.15 m behind the home tool (and whose −z face 0.1 m above it).
  robot::RobotData data(panda());
  robot::update(panda(), data, panda().home(), Eigen::VectorXd::Zero(7));
  const Eigen::Vector3d p0 = robot::frame_pose(panda(), data, panda().tool_frame()).translation();
  options.cartesian_limits->p_min = Eigen::Vector3d(0.0, -0.6, p0.z() + 0.1);
  options.cartesian_limits->p_max = Eigen::Vector3d(p0.x() - 0.15, 0.6, 1.0);
  DefaultStackIds ids;
  Controller controller(panda(), make_default_stack(panda(), options, &ids),
                        testing::kinematic_settings());
  KinematicLoop loop(controller);  // resets at home, outside the box
  const Eigen::Vector3d x_d0 = controller.data().X_Wd.translation();
  EXPECT_LE(x_d0.x(), options.cartesian_limits->p_max.x());
  EXPECT_GE(x_d0.z(), options.cartesian_limits->p_min.z());
  static_cast<tasks::TargetTask&>(controller.stack().task(ids.target))
      .reset_target(controller.data().X_Wd);
  Recorder recorder;
  for (int k = 0; k < 4000; ++k) {
    ASSERT_FALSE(is_fault(loop.step())) << "tick " << k;
    recorder.add(controller.data());
  }
  const analysis::LimitCheckReport report = analysis::check_limits(recorder.log, panda().limits());
  EXPECT_EQ(report.violation_count, 0)
      << (report.violations.empty() ? "" : report.violations[0].quantity);
  const Eigen::Vector3d p = controller.data().context.X_Wa.translation();
  EXPECT_LE(p.x(), options.cartesian_limits->p_max.x() + 1e-3);
  EXPECT_GE(p.z(), options.cartesian_limits->p_min.z() - 1e-3);
}

}  // namespace
}  // namespace ahqp::controller
