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
         finite_non_negative(freeze_level) && finite_non_negative(freeze_time) &&
         finite_non_negative(learn_delay) && learn_delay <= kMaxLearnDelay &&
         std::isfinite(transient_sigma) && transient_sigma > 0.0;
}

GravityEstimator::GravityEstimator(const robot::RobotModel& model,
                                   const GravityEstimatorSettings& settings, double dt)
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
  // Sized for at most kMaxLearnDelay (longer settings are refused by valid()) and 10⁴ ticks.
  const double delay = std::min(settings_.learn_delay, GravityEstimatorSettings::kMaxLearnDelay);
  const double ticks = dt > 0.0 && delay > 0.0 ? std::round(delay / dt) : 0.0;
  delay_ = static_cast<int>(std::clamp(ticks, 0.0, 10000.0));
  line_Y_ = Eigen::MatrixXd::Zero(n, N * delay_);
  line_z_ = Eigen::MatrixXd::Zero(n, delay_);
  line_nu_ = Eigen::MatrixXd::Zero(n, delay_);
  nu_ = persisted_ = Eigen::VectorXd::Zero(n);
  line_w_ = Eigen::VectorXd::Zero(delay_);
  dY_ = Eigen::MatrixXd::Zero(n, N);
  dYP_ = Eigen::MatrixXd::Zero(n, N);
  change_ = Eigen::VectorXd::Zero(n);
}

void GravityEstimator::clear_delay_line() {
  head_ = 0;
  filled_ = 0;
  line_w_.setZero();
  hold_left_ = 0.0;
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
  clear_delay_line();
  transients_ = 0;
}

void GravityEstimator::reanchor(const robot::RobotData& data,
                                const Eigen::Ref<const Eigen::VectorXd>& dq) {
  r_.setZero();
  H_prev_ = robot::mass_matrix(data);
  p_.noalias() = H_prev_ * dq;
  integral_ = p_;
  anchored_ = true;
  clear_delay_line();  // observations from before the braking mode are not learned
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

bool GravityEstimator::transient(const Eigen::Ref<const Eigen::MatrixXd>& Y_old,
                                 const Eigen::Ref<const Eigen::VectorXd>& z_old) {
  // d = (z − Y θ) − (z_old − Y_old θ): with θ's error ε, d = ΔY ε + noise for a gravity error.
  dY_ = Y_;
  dY_ -= Y_old;
  change_ = z_;
  change_ -= z_old;
  change_.noalias() -= dY_ * theta_;
  dYP_.noalias() = dY_ * P_;
  const double noise2 = 2.0 * settings_.noise * settings_.noise;
  for (int i = 0; i < n_; ++i) {
    const double variance = dYP_.row(i).dot(dY_.row(i)) + noise2;
    const double bound = settings_.transient_sigma * std::sqrt(std::max(variance, 0.0)) +
                         2.0 * settings_.friction_torque;
    if (!(std::abs(change_(i)) <= bound)) return true;
  }
  return false;
}

void GravityEstimator::learn(const Eigen::Ref<const Eigen::MatrixXd>& Y,
                             const Eigen::Ref<const Eigen::VectorXd>& z, double weight,
                             double forget_fraction) {
  if (forget_fraction > 0.0) P_ += forget_fraction * P0_;
  if (!(weight > 0.0) || !std::isfinite(weight)) return;
  // Kalman update of θ with z = Y θ + v, v ~ N(0, noise² / weight).
  PYt_.noalias() = P_ * Y.transpose();
  S_.noalias() = Y * PYt_;
  S_.diagonal().array() += settings_.noise * settings_.noise / weight;
  llt_.compute(S_);
  if (llt_.info() != Eigen::Success) return;
  gain_ = PYt_.transpose();
  llt_.solveInPlace(gain_);  // S⁻¹ (P Yᵀ)ᵀ; the gain is its transpose
  innovation_ = z;
  innovation_.noalias() -= Y * theta_;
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
    const bool window = window_left_ > 0.0 && allow_window;
    if (window) {
      window_left_ -= dt;
      const double forget =
          settings_.identify_forget > 0.0 ? std::min(1.0, dt / settings_.identify_forget) : 1.0;
      learn(Y_, z_, 1.0, forget);
    }
    if (delay_ == 0) {
      if (!window && weight > 0.0) learn(Y_, z_, weight, 0.0);
    } else {
      hold_left_ = std::max(0.0, hold_left_ - dt);
      const int N = 4 * n_;
      if (filled_ == delay_ && !window) {
        // The oldest observation: learned now, unless the torque jumped since it was made.
        const auto Y_old = line_Y_.middleCols(static_cast<Eigen::Index>(head_) * N, N);
        const auto z_old = line_z_.col(head_);
        if (transient(Y_old, z_old)) {
          ++transients_;
          hold_left_ = settings_.freeze_time;
          line_w_.setZero();
        } else if (hold_left_ <= 0.0 && line_w_(head_) > 0.0) {
          // Only the part of its innovation that persisted since (same sign, smallest size).
          nu_ = z_;
          nu_.noalias() -= Y_ * theta_;
          for (int i = 0; i < n_; ++i) {
            const double first = line_nu_(i, head_);
            double kept = std::min(std::abs(first), first >= 0.0 ? nu_(i) : -nu_(i));
            for (int k = 1; k < delay_ && kept > 0.0; ++k) {
              const double v = line_nu_(i, (head_ + k) % delay_);
              kept = std::min(kept, first >= 0.0 ? v : -v);
            }
            persisted_(i) = first != 0.0 && kept > 0.0 ? kept / std::abs(first) : 0.0;
          }
          // z_eff = Y θ + persisted ⊙ (z − Y θ) at the old configuration (nu_ as scratch).
          nu_.noalias() = Y_old * theta_;
          change_ = z_old;
          change_ -= nu_;
          nu_ += persisted_.cwiseProduct(change_);
          learn(Y_old, nu_, line_w_(head_), 0.0);
        }
      }
      line_Y_.middleCols(static_cast<Eigen::Index>(head_) * N, N) = Y_;
      line_z_.col(head_) = z_;
      line_nu_.col(head_) = z_;
      line_nu_.col(head_).noalias() -= Y_ * theta_;
      line_w_(head_) = window || hold_left_ > 0.0 ? 0.0 : weight;
      head_ = (head_ + 1) % delay_;
      filled_ = std::min(filled_ + 1, delay_);
    }
    torque_.noalias() = Y_ * theta_;
    torque_ = torque_.cwiseMax(-limit_).cwiseMin(limit_);
  } else {
    torque_.setZero();
  }
  return torque_;
}

}  // namespace ahqp::controller
