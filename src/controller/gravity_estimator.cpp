#include <ahqp/controller/gravity_estimator.hpp>

#include <algorithm>
#include <cmath>

namespace ahqp::controller {
namespace {

constexpr double kGravity = 9.81;  // m/s², along −z of W (the models' MuJoCo default)

bool finite_non_negative(double v) {
  return std::isfinite(v) && v >= 0.0;
}

}  // namespace

bool GravityEstimatorSettings::valid() const {
  return finite_non_negative(observer_gain) && finite_non_negative(identify_time) &&
         finite_non_negative(identify_forget) && std::isfinite(learn_distance) &&
         learn_distance > 0.0 && std::isfinite(learn_acceleration) && learn_acceleration > 0.0 &&
         finite_non_negative(learn_speed) && std::isfinite(noise) && noise > 0.0 &&
         finite_non_negative(mass_fraction) && finite_non_negative(payload_mass) &&
         finite_non_negative(payload_reach) && finite_non_negative(payload_offset) &&
         finite_non_negative(friction_torque) && finite_non_negative(limit_fraction) &&
         finite_non_negative(freeze_level) && finite_non_negative(freeze_time);
}

GravityEstimator::GravityEstimator(const robot::RobotModel& model,
                                   const GravityEstimatorSettings& settings)
    : model_(model), settings_(settings), n_(model.num_joints()) {
  const int n = n_, N = 4 * n;
  prior_.resize(N);
  for (int k = 0; k < n; ++k) {
    const robot::RobotModel::JointBody body = model.joint_body(k);
    frames_.push_back(body.frame);
    double var_m = std::pow(std::max(settings_.mass_fraction * body.mass, 0.01), 2);
    // δ(m c) = δm c for a mass scaled about its own centre; 5 cm more for a shifted one.
    Eigen::Matrix3d var_mc =
        var_m * std::pow(body.com.norm() + 0.05, 2) * Eigen::Matrix3d::Identity();
    if (k == n - 1) {
      // The payload sits along the last joint's axis (a tool on the flange) within its offset.
      const double m = settings_.payload_mass;
      var_m += m * m;
      const Eigen::Matrix3d along = body.axis * body.axis.transpose();
      var_mc += std::pow(m * settings_.payload_reach, 2) * along +
                std::pow(m * settings_.payload_offset, 2) * (Eigen::Matrix3d::Identity() - along);
    }
    prior_(4 * k) = var_m;
    prior_block_.push_back(var_mc);
  }
  theta_ = Eigen::VectorXd::Zero(N);
  P0_ = Eigen::MatrixXd::Zero(N, N);
  for (int k = 0; k < n; ++k) {
    P0_(4 * k, 4 * k) = prior_(4 * k);
    P0_.block<3, 3>(4 * k + 1, 4 * k + 1) = prior_block_[static_cast<std::size_t>(k)];
  }
  P_ = P0_;
  dead_ = Eigen::VectorXd::Constant(n, settings_.friction_torque);
  Y_ = Eigen::MatrixXd::Zero(n, N);
  J_ = Eigen::MatrixXd::Zero(6, n);
  PYt_ = Eigen::MatrixXd::Zero(N, n);
  S_ = Eigen::MatrixXd::Zero(n, n);
  gain_ = Eigen::MatrixXd::Zero(n, N);
  llt_ = Eigen::LLT<Eigen::MatrixXd>(n);
  z_ = innovation_ = torque_ = Eigen::VectorXd::Zero(n);
  limit_ = settings_.limit_fraction * model.limits().tau_max;
  r_ = integral_ = p_ = Eigen::VectorXd::Zero(n);
  H_prev_ = Eigen::MatrixXd::Zero(n, n);
}

void GravityEstimator::reset(const robot::RobotData& data,
                             const Eigen::Ref<const Eigen::VectorXd>& dq) {
  theta_.setZero();
  P_ = P0_;
  torque_.setZero();
  r_.setZero();
  H_prev_ = robot::mass_matrix(data);
  p_.noalias() = H_prev_ * dq;
  integral_ = p_;
  anchored_ = true;
  window_left_ = settings_.identify_time;
}

void GravityEstimator::reanchor(const robot::RobotData& data,
                                const Eigen::Ref<const Eigen::VectorXd>& dq) {
  r_.setZero();
  H_prev_ = robot::mass_matrix(data);
  p_.noalias() = H_prev_ * dq;
  integral_ = p_;
  anchored_ = true;
}

void GravityEstimator::identify(double duration) {
  window_left_ = std::max(window_left_, duration >= 0.0 ? duration : settings_.identify_time);
}

double GravityEstimator::motion_weight(const Eigen::Ref<const Eigen::VectorXd>& dq_d,
                                       const Eigen::Ref<const Eigen::VectorXd>& ddq_d,
                                       double dt) const {
  const double speed = dq_d.cwiseAbs().maxCoeff();
  if (!(speed >= settings_.learn_speed)) return 0.0;
  const double travel = speed * dt / settings_.learn_distance;
  return travel / (1.0 + ddq_d.cwiseAbs().maxCoeff() / settings_.learn_acceleration);
}

void GravityEstimator::regressor(const robot::RobotData& data,
                                 Eigen::Ref<Eigen::MatrixXd> Y) const {
  const Eigen::Vector3d g(0.0, 0.0, -kGravity);
  Eigen::Matrix3d g_cross;
  g_cross << 0.0, -g.z(), g.y(), g.z(), 0.0, -g.x(), -g.y(), g.x(), 0.0;
  auto& J = const_cast<Eigen::MatrixXd&>(J_);  // scratch, sized at construction
  for (int k = 0; k < n_; ++k) {
    const int frame = frames_[static_cast<std::size_t>(k)];
    robot::frame_jacobian(model_, data, frame, J);
    const Eigen::Matrix3d R = robot::frame_pose(model_, data, frame).linear();
    // A point mass m at p = o + R c: g(q) = −J_pᵀ m g = −m J_vᵀ g + J_ωᵀ [g]× R (m c).
    Y.col(4 * k).noalias() = -J.topRows<3>().transpose() * g;
    Y.middleCols<3>(4 * k + 1).noalias() = J.bottomRows<3>().transpose() * (g_cross * R);
  }
}

void GravityEstimator::learn(const Eigen::VectorXd& z, double weight, double forget_fraction) {
  if (forget_fraction > 0.0) P_ += forget_fraction * P0_;
  if (!(weight > 0.0) || !std::isfinite(weight)) return;
  // Kalman update of θ with z = Y θ + v, v ~ N(0, noise² / weight).
  PYt_.noalias() = P_ * Y_.transpose();
  S_.noalias() = Y_ * PYt_;
  S_.diagonal().array() += settings_.noise * settings_.noise / weight;
  llt_.compute(S_);
  if (llt_.info() != Eigen::Success) return;
  gain_ = PYt_.transpose();
  llt_.solveInPlace(gain_);  // S⁻¹ (P Yᵀ)ᵀ; the gain is its transpose
  innovation_ = z;
  innovation_.noalias() -= Y_ * theta_;
  // Within ±friction_torque of the prediction, friction can explain the residual: not learned.
  for (int i = 0; i < n_; ++i) {
    const double v = innovation_(i);
    innovation_(i) = v > dead_(i) ? v - dead_(i) : (v < -dead_(i) ? v + dead_(i) : 0.0);
  }
  theta_.noalias() += gain_.transpose() * innovation_;
  P_.noalias() -= PYt_ * gain_;
  // Keep P symmetric against rounding.
  for (int i = 0; i < P_.rows(); ++i) {
    for (int j = i + 1; j < P_.cols(); ++j) {
      const double mean = 0.5 * (P_(i, j) + P_(j, i));
      P_(i, j) = P_(j, i) = mean;
    }
  }
}

const Eigen::VectorXd& GravityEstimator::update(
    double dt, const robot::RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& dq,
    const Eigen::Ref<const Eigen::VectorXd>& tau_applied, double weight, bool allow_window) {
  const Eigen::MatrixXd& H = robot::mass_matrix(data);
  if (!anchored_) reset(data, dq);
  // Momentum observer: p = H q̇, ṗ = τ − m − D q̇ + Ḣ q̇ + (what the model does not explain);
  // r = K_o (p − ∫(τ − m − D q̇ + Ḣ q̇ + r)) follows that torque with time constant 1/K_o.
  p_.noalias() = H * dq;
  H_prev_ -= H;  // −Ḣ Δt (no temporary: a product of a difference would allocate one)
  z_.noalias() = H_prev_ * dq;
  integral_ -= z_;  // + Ḣ q̇ Δt
  integral_ += dt * (tau_applied - robot::bias(data) + r_);
  integral_ -= dt * model_.joint_damping().cwiseProduct(dq);
  r_ = settings_.observer_gain * (p_ - integral_);
  H_prev_ = H;
  if (!r_.allFinite()) {  // a broken state: start the observer again, keep θ
    r_.setZero();
    integral_ = p_;
  }
  regressor(data, Y_);
  if (settings_.enabled) {
    z_ = -r_;  // the true gravity minus the model's (plus friction and external torques)
    if (window_left_ > 0.0 && allow_window) {
      window_left_ -= dt;
      const double forget =
          settings_.identify_forget > 0.0 ? std::min(1.0, dt / settings_.identify_forget) : 1.0;
      learn(z_, 1.0, forget);
    } else if (weight > 0.0) {
      learn(z_, weight, 0.0);
    }
    torque_.noalias() = Y_ * theta_;
    torque_ = torque_.cwiseMax(-limit_).cwiseMin(limit_);
  } else {
    torque_.setZero();
  }
  return torque_;
}

}  // namespace ahqp::controller
