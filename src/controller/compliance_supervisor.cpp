#include <ahqp/controller/compliance_supervisor.hpp>

#include <algorithm>
#include <cmath>

namespace ahqp::controller {
namespace {

constexpr double kRateTime = 0.1;  // s, the low-pass whose lag measures the rate of q − q_d

}  // namespace

std::string_view to_string(Behaviour behaviour) {
  return behaviour == Behaviour::kFree ? "free" : "constrained";
}

bool SupervisorSettings::valid() const {
  return std::isfinite(threshold) && std::isfinite(release) && release >= 0.0 &&
         release < threshold && std::isfinite(dwell_on) && dwell_on >= 0.0 &&
         std::isfinite(dwell_off) && dwell_off >= 0.0 && std::isfinite(offset_time) &&
         offset_time >= 0.0 && std::isfinite(rest_rate) && rest_rate >= 0.0 &&
         std::isfinite(offset_limit) && offset_limit >= 0.0 && std::isfinite(identify_time) &&
         identify_time >= 0.0 && std::isfinite(identify_tau) && identify_tau >= 0.0 &&
         std::isfinite(identify_limit) && identify_limit >= 0.0 && std::isfinite(friction_torque) &&
         friction_torque >= 0.0 && !std::isnan(release_power);
}

ComplianceSupervisor::ComplianceSupervisor(const SupervisorSettings& settings, int max_events,
                                           int num_joints)
    : settings_(settings),
      events_(static_cast<std::size_t>(max_events > 0 ? max_events : 1)),
      error_(Eigen::VectorXd::Zero(std::max(num_joints, 0))),
      none_(Eigen::VectorXd::Zero(std::max(num_joints, 0))),
      smooth_(Eigen::VectorXd::Zero(std::max(num_joints, 0))),
      offset_(Eigen::VectorXd::Zero(std::max(num_joints, 0))),
      offset_joint_(Eigen::VectorXd::Zero(std::max(num_joints, 0))),
      weights_(Eigen::VectorXd::Ones(std::max(num_joints, 0))),
      base_(Eigen::VectorXd::Zero(std::max(num_joints, 0))),
      identify_left_(settings.identify_time) {}

void ComplianceSupervisor::identify() {
  if (behaviour_ == Behaviour::kConstrained) identify_left_ = settings_.identify_time;
}

void ComplianceSupervisor::set_motion(double dt, double power) {
  constexpr double kMotionTime = 0.2;  // s
  if (std::isfinite(power)) motion_ += std::min(1.0, dt / kMotionTime) * (power - motion_);
}

bool ComplianceSupervisor::set_joint_weights(const Eigen::Ref<const Eigen::VectorXd>& weights) {
  if (weights.size() != weights_.size() || !weights.allFinite() || (weights.array() < 0.0).any())
    return false;
  weights_ = weights;
  base_.setZero();
  offset_.setZero();
  offset_joint_.setZero();
  smooth_.setZero();
  return true;
}

void ComplianceSupervisor::reset() {
  behaviour_ = Behaviour::kConstrained;
  above_time_ = 0.0;
  below_time_ = 0.0;
  offset_.setZero();
  offset_joint_.setZero();
  base_.setZero();
  smooth_.setZero();
  deviation_ = 0.0;
  motion_ = 0.0;
  identify_left_ = settings_.identify_time;
}

bool ComplianceSupervisor::update(double t, double dt, const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& q_d) {
  return update(t, dt, q, q_d, none_);
}

bool ComplianceSupervisor::update(double t, double dt, const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                  const Eigen::Ref<const Eigen::VectorXd>& expected) {
  error_ = weights_.cwiseProduct(q - q_d - expected);
  deviation_ = (error_ - offset_).cwiseAbs().maxCoeff();
  // A first-order low-pass lags a ramp of rate r by r·T: the lag is the rate's measure.
  smooth_ += std::min(1.0, dt / kRateTime) * (error_ - smooth_);
  const bool at_rest = (error_ - smooth_).cwiseAbs().maxCoeff() < settings_.rest_rate * kRateTime;
  if (identify_left_ > 0.0 && behaviour_ == Behaviour::kConstrained && offset_.size() > 0) {
    // Identification: nobody touches the arm, whatever q − q_d − l holds is the model's error.
    identify_left_ -= dt;
    const double fraction =
        settings_.identify_tau > 0.0 ? std::min(1.0, dt / settings_.identify_tau) : 1.0;
    offset_ += fraction * (error_ - offset_);
    offset_ = offset_.cwiseMax(-settings_.identify_limit).cwiseMin(settings_.identify_limit);
    base_ = offset_;
    update_offset_joint();
    // No switch during the window: judged as if at the offset.
    return update(t, dt, 0.0);
  }
  identify_left_ = 0.0;
  // Learn the offset only at rest in the constrained behaviour: a push, a pull or a person's
  // slowly growing force freezes it, so that they are judged against the offset from before.
  if (settings_.offset_time > 0.0 && behaviour_ == Behaviour::kConstrained && at_rest &&
      deviation_ < settings_.threshold) {
    const double fraction = std::min(1.0, dt / settings_.offset_time);
    offset_ += fraction * (error_ - offset_);
    offset_ = offset_.cwiseMax((base_.array() - settings_.offset_limit).matrix())
                  .cwiseMin((base_.array() + settings_.offset_limit).matrix());
    update_offset_joint();
  }
  return update(t, dt, deviation_);
}

void ComplianceSupervisor::update_offset_joint() {
  for (Eigen::Index i = 0; i < offset_.size(); ++i)
    offset_joint_(i) = weights_(i) > 0.0 ? offset_(i) / weights_(i) : 0.0;
}

const SwitchEvent& ComplianceSupervisor::event(int k) const {
  const int size = max_events();
  const int first = num_events_ > size ? num_events_ - size : 0;
  return events_[static_cast<std::size_t>((first + k) % size)];
}

bool ComplianceSupervisor::update(double t, double dt, double e_q) {
  if (!settings_.enabled) return false;
  // A NaN e_q counts as neither above nor below (the controller's safe state handles it).
  above_time_ = e_q > settings_.threshold ? above_time_ + dt : 0.0;
  const bool at_rest = motion_ < settings_.release_power;
  below_time_ = e_q < settings_.release && at_rest ? below_time_ + dt : 0.0;
  Behaviour next = behaviour_;
  if (behaviour_ == Behaviour::kConstrained && above_time_ >= settings_.dwell_on) {
    next = Behaviour::kFree;
  } else if (behaviour_ == Behaviour::kFree && below_time_ >= settings_.dwell_off) {
    next = Behaviour::kConstrained;
  }
  if (next == behaviour_) return false;
  behaviour_ = next;
  above_time_ = 0.0;
  below_time_ = 0.0;
  events_[static_cast<std::size_t>(num_events_ % max_events())] = {t, next, e_q};
  ++num_events_;
  return true;
}

}  // namespace ahqp::controller
