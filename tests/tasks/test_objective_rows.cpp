// Each objective's rows against the paper's equation written out here, on random states.
#include "task_test_support.hpp"

#include <ahqp/tasks/cartesian_motion_reduction_task.hpp>
#include <ahqp/tasks/clik_task.hpp>
#include <ahqp/tasks/joint_displacement_task.hpp>
#include <ahqp/tasks/obstacle_distance_task.hpp>
#include <ahqp/tasks/posture_task.hpp>
#include <ahqp/tasks/regularisation_task.hpp>
#include <ahqp/tasks/target_task.hpp>
#include <ahqp/tasks/yield_task.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ahqp::tasks {
namespace {

using testing::random_context;
using testing::random_pose;
using testing::random_vector;
using testing::RowBuffers;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Rotation vector of R through the quaternion logarithm: independent of the code's AngleAxis path.
Eigen::Vector3d quaternion_log(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0) q.coeffs() *= -1;
  const double s = q.vec().norm();
  if (s < 1e-15) return Eigen::Vector3d::Zero();
  return 2.0 * std::atan2(s, q.w()) * q.vec() / s;
}

// x_1 ⊖ x_2 written out: position difference and rotation vector of R_1 R_2ᵀ.
Vector6d difference(const Eigen::Isometry3d& X_1, const Eigen::Isometry3d& X_2) {
  Vector6d e;
  e << X_1.translation() - X_2.translation(),
      quaternion_log(X_1.linear() * X_2.linear().transpose());
  return e;
}

struct Case {
  Layout layout;
  int m;
};
const Case kCases[] = {{Layout::kAugmented, 6},
                       {Layout::kAugmented, 3},
                       {Layout::kClassical, 6},
                       {Layout::kClassical, 3}};

TEST(ClikTask, RowsAreEquationTenAugmentedAndSixClassical) {
  std::mt19937 rng(10);
  const robot::JointLimits limits = testing::panda_limits();
  for (const Case& c : kCases) {
    const VariableLayout layout{c.layout, 7, c.m};
    for (int k = 0; k < 50; ++k) {
      TickContext context = random_context(rng, layout, limits);
      const Vector6d K_p = (random_vector(rng, 6).array().abs() * 20).matrix();
      const ClikTask task(K_p);
      RowBuffers rows(task, layout);
      rows.write(task, context);
      ASSERT_EQ(rows.A.rows(), c.m);
      const Eigen::VectorXd chi = random_vector(rng, layout.num_variables());
      const Eigen::VectorXd dq = chi.head(7);
      const Vector6d e = difference(context.X_Wd_prev, context.X_Wa);
      Eigen::VectorXd expected(c.m);
      if (layout.augmented()) {
        // (9): J q̇ − ẋ_d − K_p (x_d(t−Δt) + ẋ_d Δt − x_a).
        const Eigen::VectorXd xdot = chi.tail(c.m);
        for (int r = 0; r < c.m; ++r) {
          expected(r) = context.J.row(r).dot(dq) - xdot(r) - K_p(r) * (e(r) + xdot(r) * context.dt);
        }
      } else {
        // (6): J q̇ − (ẋ_d + K_p (x_d − x_a)).
        for (int r = 0; r < c.m; ++r) {
          expected(r) = context.J.row(r).dot(dq) - context.xdot_d_ref(r) - K_p(r) * e(r);
        }
      }
      EXPECT_LT((rows.A * chi - rows.b - expected).norm(), 1e-9);
    }
  }
}

TEST(TargetTask, RowsAreEquationTwelveWithGain) {
  std::mt19937 rng(11);
  const robot::JointLimits limits = testing::panda_limits();
  TargetTaskSettings settings;
  settings.max_linear_speed = kInf;
  settings.max_angular_speed = kInf;
  settings.smoothing_time = 0.0;
  for (const Case& c : kCases) {
    const VariableLayout layout{c.layout, 7, c.m};
    for (int k = 0; k < 50; ++k) {
      TickContext context = random_context(rng, layout, limits);
      settings.K_t = 1.0 + 10.0 * std::abs(random_vector(rng, 1)(0));
      // Targets within π of the reference so that the rotation vector is unique.
      Eigen::Isometry3d X_t = random_pose(rng);
      TargetTask task(X_t, settings);
      RowBuffers rows(task, layout);
      rows.write(task, context);
      if (!layout.augmented()) {
        EXPECT_EQ(rows.A.rows(), 0);
        continue;
      }
      const Eigen::VectorXd chi = random_vector(rng, layout.num_variables());
      // ‖x_d − x_t‖ with x_d = x_d(t−Δt) + ẋ_d Δt, the step asked for scaled by K_t Δt.
      const Vector6d e = difference(X_t, context.X_Wd_prev);
      const Eigen::VectorXd expected =
          context.dt * chi.tail(c.m) - settings.K_t * context.dt * e.head(c.m);
      EXPECT_LT((rows.A * chi - rows.b - expected).norm(), 1e-9);
    }
  }
}

TEST(TargetTask, RequestedSpeedIsCappedAndTargetChangesAreFiltered) {
  std::mt19937 rng(12);
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context = random_context(rng, layout, limits);
  context.X_Wd_prev = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_t = Eigen::Isometry3d::Identity();
  X_t.translation() << 2.0, 0.0, 0.0;
  TargetTaskSettings settings;  // defaults: 0.5 m/s cap, 0.2 s smoothing, one stage
  TargetTask task(X_t, settings);
  RowBuffers rows(task, layout);
  rows.write(task, context);
  // The requested ẋ_d is b / Δt (A's ẋ_d block is Δt I).
  EXPECT_NEAR((rows.b.head(3) / context.dt).norm(), settings.max_linear_speed, 1e-12);

  // A new target reaches the rows through a first-order filter: after one time constant the
  // filtered target has covered 1 − e⁻¹ of the step (to the accuracy of the discrete filter).
  Eigen::Isometry3d X_new = X_t;
  X_new.translation() << 2.0, 0.3, 0.0;
  task.set_target(X_new);
  const int ticks = static_cast<int>(std::round(settings.smoothing_time / context.dt));
  double previous = 0.0;
  for (int k = 0; k < ticks; ++k) {
    task.advance(context);
    const double y = task.filtered_target().translation().y();
    EXPECT_GT(y, previous);
    previous = y;
  }
  EXPECT_NEAR(previous / 0.3, 1.0 - std::exp(-1.0), 2e-3);
}

// Issue 12.6: with two stages the requested ẋ_d does not step its acceleration at a target change.
// One stage moves the filtered target by Δt/T of the step in the first tick, so the requested
// velocity K_t (x_t − x_d) changes by K_t · 0.3 m · Δt/T = 6 mm/s at once; two stages of T/2 move
// it by (2Δt/T)² of the step, and after T it has covered 1 − 3e⁻² (critically damped).
TEST(TargetTask, TwoStageSmoothingStartsATargetChangeWithoutAVelocityStep) {
  std::mt19937 rng(22);
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context = random_context(rng, layout, testing::panda_limits());
  context.X_Wd_prev = Eigen::Isometry3d::Identity();
  const auto first_changes = [&](int stages) {
    TargetTaskSettings settings;
    settings.smoothing_stages = stages;
    settings.max_linear_speed = kInf;
    TargetTask task(Eigen::Isometry3d::Identity(), settings);
    RowBuffers rows(task, layout);
    Eigen::Isometry3d X_new = Eigen::Isometry3d::Identity();
    X_new.translation() << 0.0, 0.3, 0.0;
    task.set_target(X_new);
    std::vector<double> v{0.0};  // the requested y speed before the change
    const int ticks = static_cast<int>(std::round(settings.smoothing_time / context.dt));
    for (int k = 0; k < ticks; ++k) {
      task.advance(context);
      rows.write(task, context);
      v.push_back(rows.b(1) / context.dt);
    }
    return std::make_pair(v, task.filtered_target().translation().y() / 0.3);
  };
  const auto [one, one_covered] = first_changes(1);
  const auto [two, two_covered] = first_changes(2);
  const double f = context.dt / 0.2;                            // Δt / T
  EXPECT_NEAR(one[1] - one[0], 4.0 * 0.3 * f, 1e-9);            // the step
  EXPECT_NEAR(two[1] - two[0], 4.0 * 0.3 * 4.0 * f * f, 1e-9);  // K_t · 0.3 · (2Δt/T)²
  EXPECT_LT(two[1] - two[0], 0.05 * (one[1] - one[0]));
  for (std::size_t k = 2; k < two.size(); ++k) EXPECT_GT(two[k], two[k - 1]);
  EXPECT_NEAR(two_covered, 1.0 - 3.0 * std::exp(-2.0), 5e-3);
  EXPECT_NEAR(one_covered, 1.0 - std::exp(-1.0), 2e-3);
}

TEST(PostureTask, RowsAreEquationThirteenWithGain) {
  std::mt19937 rng(13);
  const robot::JointLimits limits = testing::panda_limits();
  for (const Case& c : kCases) {
    const VariableLayout layout{c.layout, 7, c.m};
    TickContext context = random_context(rng, layout, limits);
    const Eigen::VectorXd q_ref = random_vector(rng, 7);
    const double gain = 3.0;
    const PostureTask task(q_ref, gain);
    RowBuffers rows(task, layout);
    rows.write(task, context);
    const Eigen::VectorXd chi = random_vector(rng, layout.num_variables());
    // q_d − q_ref driven at rate K: q̇ Δt − K Δt (q_ref − q_a).
    const Eigen::VectorXd expected =
        context.dt * chi.head(7) - gain * context.dt * (q_ref - context.q);
    EXPECT_LT((rows.A * chi - rows.b - expected).norm(), 1e-12);
  }
}

TEST(YieldTask, RowsRelaxTheJointReferenceTowardTheMeasuredJoints) {
  std::mt19937 rng(18);
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context = random_context(rng, layout, limits);
  const YieldTask task(4.0);
  RowBuffers rows(task, layout);
  rows.write(task, context);
  const Eigen::VectorXd chi = random_vector(rng, 13);
  // q_d(t) − q_d(t−Δt) = K_y Δt (q_a − q_d(t−Δt)).
  const Eigen::VectorXd expected =
      context.dt * chi.head(7) - 4.0 * context.dt * (context.q - context.q_d_prev);
  EXPECT_LT((rows.A * chi - rows.b - expected).norm(), 1e-12);
}

TEST(YieldTask, RowsRelaxTheJointReferenceTowardTheMeasuredJointsLessTheOffset) {
  std::mt19937 rng(19);
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  const TickContext context = random_context(rng, layout, limits);
  YieldTask task(4.0);
  const Eigen::VectorXd offset = 0.01 * random_vector(rng, 7);
  task.set_offset(offset);
  RowBuffers rows(task, layout);
  rows.write(task, context);
  const Eigen::VectorXd chi = random_vector(rng, 13);
  // q_d(t) − q_d(t−Δt) = K_y Δt (q_a − o − q_d(t−Δt)): the fixed point is q_d = q_a − o.
  const Eigen::VectorXd expected =
      context.dt * chi.head(7) - 4.0 * context.dt * (context.q - offset - context.q_d_prev);
  EXPECT_LT((rows.A * chi - rows.b - expected).norm(), 1e-12);
}

// Issue 12.1/12.2: with the joint gains, a wrench held by the joint springs, τ = Jᵀ F, moves the
// tool along F (not along K_qp⁻¹-distorted joint directions) at the admittance's speed, and the
// null space of J relaxes at K_y.
TEST(YieldTask, TheToolMovesAlongTheHeldWrenchAtTheAdmittanceSpeed) {
  std::mt19937 rng(20);
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context = random_context(rng, layout, limits);
  Eigen::VectorXd K_qp(7), K_qd(7);
  K_qp << 600, 600, 600, 600, 250, 150, 50;
  K_qd.setConstant(20.0);
  context.dq = context.dq_d_prev;  // no damping torque: the static wrench alone
  YieldTask task(5.0);
  YieldSettings settings;
  settings.cartesian = true;   // opt-in
  settings.filter_time = 0.0;  // the estimate of this tick
  settings.pseudo_inverse_damping = 1e-6;
  settings.max_acceleration = settings.max_angular_acceleration = 1e9;  // the speed law alone
  task.set_settings(settings);
  task.set_joint_gains(K_qp, K_qd);
  for (const double force : {3.0, 20.0}) {
    Vector6d F = Vector6d::Zero();
    F.head<3>() = force * Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
    const Eigen::VectorXd tau = context.J.transpose() * F;
    // The deflection that holds it, plus a null-space part of J (which holds no wrench).
    const Eigen::MatrixXd N =
        Eigen::MatrixXd::Identity(7, 7) -
        context.J.completeOrthogonalDecomposition().pseudoInverse() * context.J;
    const Eigen::VectorXd null = N * random_vector(rng, 7, 0.01);
    context.q = context.q_d_prev + tau.cwiseQuotient(K_qp) + null.cwiseQuotient(K_qp);
    task.advance(context);
    EXPECT_LT((task.wrench() - F).norm(), 1e-6 * force);
    RowBuffers rows(task, layout);
    rows.write(task, context);
    const Eigen::VectorXd dq = rows.b / context.dt;  // A = [I Δt 0]
    const Vector6d xdot = context.J * dq;
    const double speed =
        force <= settings.knee_force
            ? settings.knee_speed * std::pow(force / settings.knee_force, 2)
            : settings.knee_speed + (force - settings.knee_force) / settings.damping;
    EXPECT_LT((xdot.head<3>() - speed * F.head<3>().normalized()).norm(), 1e-6) << force;
    EXPECT_LT(xdot.tail<3>().norm(), 1e-6) << force;
    // The null-space part relaxes at K_y: N q̇ = K_y N (q − q_d).
    EXPECT_LT((N * dq - 5.0 * N * (context.q - context.q_d_prev)).norm(), 1e-6);
  }
}

// The admittance's velocity changes by at most max_acceleration Δt (max_angular_acceleration Δt)
// per tick from the tool velocity the last command asked for, J q̇_d(t − Δt), whatever the wrench;
// with a small wrench change it is the speed law itself.
TEST(YieldTask, TheAdmittanceVelocityStaysWithinItsAccelerationOfTheLastCommand) {
  std::mt19937 rng(21);
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  Eigen::VectorXd K_qp = Eigen::VectorXd::Constant(7, 400.0),
                  K_qd = Eigen::VectorXd::Constant(7, 20.0);
  YieldSettings settings;
  settings.cartesian = true;  // opt-in
  settings.filter_time = 0.0;
  settings.pseudo_inverse_damping = 1e-6;
  int limited = 0;
  for (int trial = 0; trial < 50; ++trial) {
    TickContext context = random_context(rng, layout, limits);
    context.dq = context.dq_d_prev;
    YieldTask task(5.0);
    task.set_settings(settings);
    task.set_joint_gains(K_qp, K_qd);
    Vector6d F = Vector6d::Zero();
    F.head<3>() = random_vector(rng, 3, 30.0);
    F.tail<3>() = random_vector(rng, 3, 3.0);
    context.q = context.q_d_prev + (context.J.transpose() * F).cwiseQuotient(K_qp);
    task.advance(context);
    const Vector6d commanded = context.J * context.dq_d_prev;
    const Vector6d change = task.admittance_velocity() - commanded;
    EXPECT_LE(change.head<3>().norm(), settings.max_acceleration * context.dt * (1 + 1e-12));
    EXPECT_LE(change.tail<3>().norm(),
              settings.max_angular_acceleration * context.dt * (1 + 1e-12));
    // The unlimited speed law along F̂, for comparison: when it is within reach, it is the result.
    const double f = task.wrench().head<3>().norm();
    const double v = f <= settings.knee_force
                         ? settings.knee_speed * std::pow(f / settings.knee_force, 2)
                         : settings.knee_speed + (f - settings.knee_force) / settings.damping;
    const Eigen::Vector3d wanted =
        task.wrench().head<3>() * (std::min(v, settings.max_speed) / std::max(f, 1e-300));
    if ((wanted - commanded.head<3>()).norm() <= settings.max_acceleration * context.dt) {
      EXPECT_LT((task.admittance_velocity().head<3>() - wanted).norm(), 1e-9);
    } else {
      ++limited;
      // Limited: along the change towards the law's velocity.
      EXPECT_GT(change.head<3>().dot(wanted - commanded.head<3>()), 0.0);
    }
  }
  EXPECT_GT(limited, 0);  // the random commands are far from the law: the limit is exercised
}

// The tool and x_d at the origin, the tool at rest (a person or a wall holds it), and the lead
// bound's settings of the tests below: max_lead 1 mm, the continuous bound (lead_time 20 ms).
struct LeadCase {
  VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context;
  TargetTaskSettings settings;
  explicit LeadCase(unsigned seed, double max_speed) {
    std::mt19937 rng(seed);
    context = random_context(rng, layout, testing::panda_limits());
    context.X_Wa = Eigen::Isometry3d::Identity();
    context.X_Wd_prev = Eigen::Isometry3d::Identity();
    context.dq.setZero();
    settings.smoothing_time = 0.0;
    settings.max_linear_speed = max_speed;
    settings.max_lead = 0.001;
    settings.lead_time = 0.02;
  }
};

TEST(TargetTask, LeadOfTheReferenceOverTheToolIsNotIncreasedBeyondMaxLead) {
  LeadCase c(20, kInf);
  const VariableLayout& layout = c.layout;
  TickContext& context = c.context;
  TargetTaskSettings& settings = c.settings;
  const auto requested = [&](const Eigen::Vector3d& target) {
    Eigen::Isometry3d X_t = Eigen::Isometry3d::Identity();
    X_t.translation() = target;
    TargetTask task(X_t, settings);
    RowBuffers rows(task, layout);
    rows.write(task, context);
    return Eigen::Vector3d(rows.b.head(3) / context.dt);
  };
  // Well within the bound: the rows are (12) unchanged, K_t (x_t − x_d).
  context.X_Wd_prev.translation() << 0.0001, 0.0, 0.0;
  const Eigen::Vector3d slow(0.005, 0.002, 0.0);  // K_t · 5 mm = 20 mm/s, the bound 250 mm/s
  EXPECT_LT((requested(slow) - settings.K_t * (slow - Eigen::Vector3d(0.0001, 0, 0))).norm(),
            1e-12);
  // Approaching the bound: the component along the lead d is at most
  // (max_lead² − d²) / (2 lead_time d).
  const auto margin = [&](double d) {
    return (settings.max_lead * settings.max_lead - d * d) / (2.0 * settings.lead_time * d);
  };
  const Eigen::Vector3d target(0.1, 0.05, 0.0);
  context.X_Wd_prev.translation() << 0.0005, 0.0, 0.0;
  Eigen::Vector3d v = requested(target);
  EXPECT_NEAR(v.x(), margin(0.0005), 1e-12);
  EXPECT_NEAR(v.y(), settings.K_t * 0.05, 1e-12);
  // x_d 2 mm ahead of the tool along x, target further along x and to the side: the component
  // along the lead is removed, the side component is kept.
  context.X_Wd_prev.translation() << 0.002, 0.0, 0.0;
  v = requested(target);
  const Eigen::Vector3d unbounded = settings.K_t * (target - Eigen::Vector3d(0.002, 0, 0));
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), unbounded.y(), 1e-12);
  // A target back towards the tool: the motion reduces the lead and is kept as it is.
  const Eigen::Vector3d back(-0.1, 0.0, 0.0);
  EXPECT_LT((requested(back) - settings.K_t * (back - Eigen::Vector3d(0.002, 0, 0))).norm(), 1e-12);
  // The on/off bound (lead_time 0): within max_lead nothing is removed, beyond it the whole
  // component along the lead.
  settings.lead_time = 0.0;
  context.X_Wd_prev.translation() << 0.0009, 0.0, 0.0;
  EXPECT_NEAR(requested(target).x(), settings.K_t * (0.1 - 0.0009), 1e-12);
  context.X_Wd_prev.translation() << 0.002, 0.0, 0.0;
  EXPECT_NEAR(requested(target).x(), 0.0, 1e-12);
  settings.lead_time = 0.02;
  // A tool moving along the lead at 0.3 m/s: x_d may follow it at that speed plus the margin.
  context.dq =
      context.J.topRows(3).completeOrthogonalDecomposition().solve(Eigen::Vector3d(0.3, 0.0, 0.0));
  context.X_Wd_prev.translation() << 0.0005, 0.0, 0.0;
  v = requested(target);
  EXPECT_NEAR(v.x(), 0.3 + margin(0.0005), 1e-9);
}

// Issue 12.6: with a lead_time the requested ẋ_d is continuous in the lead. The on/off removal of
// the component at max_lead (lead_time 0) makes it jump by the whole reach speed between two ticks
// whose leads differ by a micrometre, and ẋ_d chattered on the jerk limit while a person held the
// tool.
TEST(TargetTask, RequestedVelocityIsContinuousInTheLead) {
  LeadCase c(21, 0.5);
  const VariableLayout& layout = c.layout;
  TickContext& context = c.context;
  const TargetTaskSettings& settings = c.settings;
  Eigen::Isometry3d X_t = Eigen::Isometry3d::Identity();
  X_t.translation() << 0.3, 0.0, 0.0;
  const TargetTask task(X_t, settings);
  RowBuffers rows(task, layout);
  // The largest change of the requested speed between leads a step h apart, over [0, 2 max_lead].
  const auto largest_step = [&](double h) {
    double previous = -1.0, largest = 0.0;
    for (int k = 0; k * h <= 2.0 * settings.max_lead; ++k) {
      context.X_Wd_prev.translation() << k * h, 0.0, 0.0;
      rows.write(task, context);
      const double v = rows.b(0) / context.dt;
      if (previous >= 0.0) largest = std::max(largest, std::abs(v - previous));
      previous = v;
    }
    return largest;
  };
  // Lipschitz: ten times finer steps, ten times smaller changes (the on/off bound: 0.5 m/s for
  // any step across max_lead). The steepest part, where the bound meets the 0.5 m/s cap at
  // d ≈ 50 µm, changes by 10⁴ (m/s)/m.
  const double coarse = largest_step(1e-6), fine = largest_step(1e-7);
  EXPECT_LE(coarse, 0.011);
  EXPECT_LE(fine, 0.0011);
  context.X_Wd_prev.translation() << 0.0015, 0.0, 0.0;
  rows.write(task, context);
  const double previous = rows.b(0) / context.dt;
  EXPECT_NEAR(previous, 0.0, 1e-12);  // beyond max_lead nothing is added along the lead
}

TEST(RegularisationTask, RowsAreEquationElevenOnTheSelectedPart) {
  std::mt19937 rng(14);
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context = random_context(rng, layout, limits);
  const Eigen::VectorXd chi = random_vector(rng, 13);
  const double rho = 0.7;
  struct Expect {
    RegularisedPart part;
    int first, count;
  };
  for (const Expect& e :
       {Expect{RegularisedPart::kJointVelocity, 0, 7},
        Expect{RegularisedPart::kCartesianVelocity, 7, 6}, Expect{RegularisedPart::kBoth, 0, 13}}) {
    for (RegularisationMode mode : {RegularisationMode::kMagnitude, RegularisationMode::kChange}) {
      const RegularisationTask task(rho, e.part, mode);
      RowBuffers rows(task, layout);
      rows.write(task, context);
      Eigen::VectorXd expected = rho * chi.segment(e.first, e.count);
      if (mode == RegularisationMode::kChange) {
        expected -= rho * context.chi_prev.segment(e.first, e.count);
      }
      EXPECT_LT((rows.A * chi - rows.b - expected).norm(), 1e-12);
    }
  }
  // The Cartesian part does not exist in the classical layout.
  const RegularisationTask cartesian(rho, RegularisedPart::kCartesianVelocity);
  EXPECT_EQ(cartesian.row_counts({Layout::kClassical, 7, 6}).equalities, 0);
}

TEST(JointDisplacementTask, RowsAreWeightedDisplacement) {
  std::mt19937 rng(15);
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context = random_context(rng, layout, limits);
  const Eigen::VectorXd w = random_vector(rng, 7).cwiseAbs();
  const JointDisplacementTask task(w);
  RowBuffers rows(task, layout);
  rows.write(task, context);
  const Eigen::VectorXd chi = random_vector(rng, 13);
  // q_d(t) − q_d(t−Δt) = q̇ Δt, weighted.
  const Eigen::VectorXd expected = w.cwiseProduct(chi.head(7)) * context.dt;
  EXPECT_LT((rows.A * chi - rows.b - expected).norm(), 1e-12);
}

TEST(CartesianMotionReductionTask, RowsAreVelocityOrFiniteDifferenceAcceleration) {
  std::mt19937 rng(16);
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context = random_context(rng, layout, limits);
  const Eigen::VectorXd chi = random_vector(rng, 13);
  const double w = 2.0;
  const CartesianMotionReductionTask velocity(CartesianReduction::kVelocity, w);
  RowBuffers v_rows(velocity, layout);
  v_rows.write(velocity, context);
  EXPECT_LT((v_rows.A * chi - v_rows.b - w * chi.tail(6)).norm(), 1e-12);
  const CartesianMotionReductionTask acceleration(CartesianReduction::kAcceleration, w);
  RowBuffers a_rows(acceleration, layout);
  a_rows.write(acceleration, context);
  const Eigen::VectorXd ddx = (chi.tail(6) - context.xdot_d_prev) / context.dt;
  EXPECT_LT((a_rows.A * chi - a_rows.b - w * ddx).norm(), 1e-9 * ddx.norm());
}

TEST(ObstacleDistanceTask, RowsPushTheReferenceAwayInsideTheActivationZone) {
  std::mt19937 rng(17);
  const robot::JointLimits limits = testing::panda_limits();
  const VariableLayout layout{Layout::kAugmented, 7, 6};
  TickContext context = random_context(rng, layout, limits);
  const Eigen::Vector3d p = context.X_Wd_prev.translation();
  const Eigen::Vector3d direction = Eigen::Vector3d(1, 2, 2) / 3.0;
  const double safe = 0.05, active = 0.15, gain = 5.0, radius = 0.1;
  // Obstacle 0 at distance 0.1 (inside the zone), obstacle 1 at 0.3 (outside).
  std::vector<SphereObstacle> obstacles{{p - direction * (radius + 0.1), radius},
                                        {p - direction * (radius + 0.3), radius}};
  const ObstacleDistanceTask task(obstacles, safe, active, gain);
  RowBuffers rows(task, layout);
  rows.write(task, context);
  const Eigen::VectorXd chi = random_vector(rng, 13);
  const double alpha = (active - 0.1) / (active - safe);
  const double expected = alpha * direction.dot(chi.segment<3>(7)) - alpha * gain * (safe - 0.1);
  EXPECT_NEAR((rows.A.row(0) * chi)(0) - rows.b(0), expected, 1e-12);
  EXPECT_LT(rows.A.row(1).norm() + std::abs(rows.b(1)), 1e-15);
}

}  // namespace
}  // namespace ahqp::tasks
