#include <ahqp/controller/tracking_lag.hpp>

#include <algorithm>
#include <cmath>

namespace ahqp::controller {

TrackingLag::TrackingLag(int num_joints)
    : lag_(Eigen::VectorXd::Zero(std::max(num_joints, 0))),
      rate_(Eigen::VectorXd::Zero(std::max(num_joints, 0))) {}

void TrackingLag::reset() {
  lag_.setZero();
  rate_.setZero();
}

void TrackingLag::step(double dt, const Eigen::Ref<const Eigen::MatrixXd>& H,
                       const Eigen::Ref<const Eigen::VectorXd>& bias,
                       const Eigen::Ref<const Eigen::VectorXd>& gravity,
                       const Eigen::Ref<const Eigen::VectorXd>& ddq_d,
                       const Eigen::Ref<const Eigen::VectorXd>& dq_d,
                       const Eigen::Ref<const Eigen::VectorXd>& K_p,
                       const Eigen::Ref<const Eigen::VectorXd>& K_d,
                       const Eigen::Ref<const Eigen::VectorXd>& D) {
  const Eigen::Index n = lag_.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double inertia = H(i, i);
    // The error's input, with the sign of l = −e: I l̈ + B l̇ + K l = −input.
    const double input = H.row(i).dot(ddq_d) + (bias(i) - gravity(i)) + D(i) * dq_d(i);
    // Implicit Euler: l̇⁺ = l̇ + Δt (−input − B l̇⁺ − K (l + Δt l̇⁺)) / I, l⁺ = l + Δt l̇⁺.
    const double denominator = inertia + dt * (K_d(i) + D(i)) + dt * dt * K_p(i);
    rate_(i) = (inertia * rate_(i) - dt * (input + K_p(i) * lag_(i))) / denominator;
    lag_(i) += dt * rate_(i);
    if (!(denominator > 0.0) || !std::isfinite(lag_(i)) || !std::isfinite(rate_(i))) {
      rate_(i) = 0.0;  // never carry a NaN (or a joint without inertia) on
      lag_(i) = 0.0;
    }
  }
}

}  // namespace ahqp::controller
