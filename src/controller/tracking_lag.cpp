#include <ahqp/controller/tracking_lag.hpp>

#include <algorithm>
#include <cmath>

namespace ahqp::controller {

TrackingLag::TrackingLag(int num_joints)
    : error_(Eigen::VectorXd::Zero(std::max(num_joints, 0))),
      rate_(Eigen::VectorXd::Zero(std::max(num_joints, 0))),
      expected_(Eigen::VectorXd::Zero(std::max(num_joints, 0))) {}

void TrackingLag::reset() {
  error_.setZero();
  rate_.setZero();
  expected_.setZero();
}

void TrackingLag::step(double dt, const Eigen::Ref<const Eigen::MatrixXd>& H,
                       const Eigen::Ref<const Eigen::VectorXd>& coriolis,
                       const Eigen::Ref<const Eigen::VectorXd>& ddq_d,
                       const Eigen::Ref<const Eigen::VectorXd>& dq_d,
                       const Eigen::Ref<const Eigen::VectorXd>& K_p,
                       const Eigen::Ref<const Eigen::VectorXd>& K_d,
                       const Eigen::Ref<const Eigen::VectorXd>& D) {
  const Eigen::Index n = error_.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double inertia = H(i, i);
    const double input = H.row(i).dot(ddq_d) + coriolis(i) + D(i) * dq_d(i);
    // Implicit Euler on (e, ė): ė⁺ = ė + Δt (input − B ė⁺ − K (e + Δt ė⁺)) / I, e⁺ = e + Δt ė⁺.
    const double damping = K_d(i) + D(i);
    const double denominator = inertia + dt * damping + dt * dt * K_p(i);
    if (!(denominator > 0.0)) {
      rate_(i) = 0.0;
      error_(i) = 0.0;
    } else {
      rate_(i) = (inertia * rate_(i) + dt * (input - K_p(i) * error_(i))) / denominator;
      error_(i) += dt * rate_(i);
    }
    if (!std::isfinite(error_(i)) || !std::isfinite(rate_(i))) {  // never carry a NaN on
      rate_(i) = 0.0;
      error_(i) = 0.0;
    }
    expected_(i) = -error_(i);
  }
}

}  // namespace ahqp::controller
