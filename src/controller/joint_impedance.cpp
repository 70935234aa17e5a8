#include <ahqp/controller/joint_impedance.hpp>

#include <algorithm>

namespace ahqp::controller {

void joint_impedance(const Eigen::Ref<const Eigen::VectorXd>& K_qp,
                     const Eigen::Ref<const Eigen::VectorXd>& K_qd,
                     const Eigen::Ref<const Eigen::VectorXd>& q_d,
                     const Eigen::Ref<const Eigen::VectorXd>& dq_d,
                     const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& dq,
                     const Eigen::Ref<const Eigen::VectorXd>& g, Eigen::Ref<Eigen::VectorXd> tau) {
  tau = K_qd.cwiseProduct(dq_d - dq) + K_qp.cwiseProduct(q_d - q) + g;
}

TorqueLimiting limit_torque(const Eigen::Ref<const Eigen::VectorXd>& tau_in,
                            const Eigen::Ref<const Eigen::VectorXd>& tau_prev,
                            const Eigen::Ref<const Eigen::VectorXd>& tau_max,
                            const Eigen::Ref<const Eigen::VectorXd>& dtau_max, double dt,
                            Eigen::Ref<Eigen::VectorXd> tau_out) {
  TorqueLimiting result;
  for (Eigen::Index i = 0; i < tau_in.size(); ++i) {
    double tau = tau_in(i);
    if (tau > tau_max(i) || tau < -tau_max(i)) {
      result.saturated = true;
      tau = std::clamp(tau, -tau_max(i), tau_max(i));
    }
    const double step = dtau_max(i) * dt;
    if (tau > tau_prev(i) + step || tau < tau_prev(i) - step) {
      result.rate_limited = true;
      tau = std::clamp(tau, tau_prev(i) - step, tau_prev(i) + step);
    }
    tau_out(i) = tau;
  }
  return result;
}

}  // namespace ahqp::controller
