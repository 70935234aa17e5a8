// TrackingLag against the physics it models: a joint (inertia I, viscous damping D) under the joint
// impedance law with a zero-order hold at 1 kHz, integrated independently with RK4 at 50 µs,
// follows a smooth reference; the predicted q − q_d matches the simulated one.
#include <ahqp/controller/tracking_lag.hpp>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include <cmath>

namespace ahqp::controller {
namespace {

struct Joint {
  double inertia, damping, K_p, K_d;
};

// Reference q_d(t) = A (1 − cos ωt): velocity A ω sin ωt, acceleration A ω² cos ωt.
struct Reference {
  double A, w;
  double q(double t) const { return A * (1.0 - std::cos(w * t)); }
  double dq(double t) const { return A * w * std::sin(w * t); }
  double ddq(double t) const { return A * w * w * std::cos(w * t); }
};

// Returns the largest |predicted − simulated| of q − q_d over 3 s and the largest |simulated|.
std::pair<double, double> compare(const Joint& j, const Reference& r) {
  const double dt = 1e-3;
  TrackingLag lag(1);
  Eigen::MatrixXd H(1, 1);
  H(0, 0) = j.inertia;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  const Eigen::VectorXd K_p = Eigen::VectorXd::Constant(1, j.K_p);
  const Eigen::VectorXd K_d = Eigen::VectorXd::Constant(1, j.K_d);
  const Eigen::VectorXd D = Eigen::VectorXd::Constant(1, j.damping);
  double q = 0.0, dq = 0.0;  // the plant, starting on the reference at rest
  double worst = 0.0, largest = 0.0;
  for (int k = 1; k <= 3000; ++k) {
    const double t0 = (k - 1) * dt;
    // The impedance torque, held over the tick (gravity compensated exactly: none here).
    const double tau = j.K_d * (r.dq(t0) - dq) + j.K_p * (r.q(t0) - q);
    const int sub = 20;
    const double h = dt / sub;
    const auto accel = [&](double v) { return (tau - j.damping * v) / j.inertia; };
    for (int s = 0; s < sub; ++s) {
      const double k1q = dq, k1v = accel(dq);
      const double k2q = dq + 0.5 * h * k1v, k2v = accel(dq + 0.5 * h * k1v);
      const double k3q = dq + 0.5 * h * k2v, k3v = accel(dq + 0.5 * h * k2v);
      const double k4q = dq + h * k3v, k4v = accel(dq + h * k3v);
      q += h / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q);
      dq += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
    const double t = k * dt;
    lag.step(dt, H, zero, zero, Eigen::VectorXd::Constant(1, r.ddq(t)),
             Eigen::VectorXd::Constant(1, r.dq(t)), K_p, K_d, D);
    const double simulated = q - r.q(t);
    worst = std::max(worst, std::abs(lag.expected()(0) - simulated));
    largest = std::max(largest, std::abs(simulated));
  }
  return {worst, largest};
}

TEST(TrackingLag, PredictsTheImpedanceLawsLagOfASingleJoint) {
  // The Panda's joint 7 (inertia with armature, the file's damping, libfranka's gains) and a
  // shoulder-like joint, each at two speeds.
  for (const Joint& joint : {Joint{0.107, 1.0, 50.0, 15.0}, Joint{1.5, 1.0, 600.0, 50.0}}) {
    for (const Reference& reference : {Reference{0.3, 3.0}, Reference{0.1, 8.0}}) {
      const auto [worst, largest] = compare(joint, reference);
      EXPECT_GT(largest, 2e-3) << "the case must lag measurably";
      // The prediction's own discretisation error (implicit Euler, the zero-order hold): below
      // 1 % of the lag here; 2 % allowed.
      EXPECT_LT(worst, 0.02 * largest) << "I " << joint.inertia << ", ω " << reference.w;
    }
  }
}

TEST(TrackingLag, AtRestOnTheReferenceThereIsNoLagAndResetClearsIt) {
  TrackingLag lag(2);
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2);
  const Eigen::VectorXd K = Eigen::VectorXd::Constant(2, 100.0);
  for (int k = 0; k < 100; ++k) lag.step(1e-3, H, zero, zero, zero, zero, K, K, K);
  EXPECT_EQ(lag.expected().cwiseAbs().maxCoeff(), 0.0);
  const Eigen::VectorXd accel = Eigen::VectorXd::Constant(2, 5.0);
  for (int k = 0; k < 100; ++k) lag.step(1e-3, H, zero, zero, accel, zero, K, K, K);
  // Accelerating forwards, the arm lags behind: q − q_d < 0.
  EXPECT_LT(lag.expected().maxCoeff(), 0.0);
  lag.reset();
  EXPECT_EQ(lag.expected().cwiseAbs().maxCoeff(), 0.0);
}

TEST(TrackingLag, ANonFiniteInputNeverCarriesOn) {
  TrackingLag lag(1);
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(1, 1);
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(1);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  const Eigen::VectorXd nan = Eigen::VectorXd::Constant(1, std::nan(""));
  lag.step(1e-3, H, one, zero, nan, one, one, one, one);
  EXPECT_TRUE(lag.expected().allFinite());
}

}  // namespace
}  // namespace ahqp::controller
