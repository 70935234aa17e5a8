#include <ahqp/controller/compliance_supervisor.hpp>

#include <cmath>

namespace ahqp::controller {

std::string_view to_string(Behaviour behaviour) {
  return behaviour == Behaviour::kFree ? "free" : "constrained";
}

bool SupervisorSettings::valid() const {
  return std::isfinite(threshold) && std::isfinite(release) && release >= 0.0 &&
         release < threshold && std::isfinite(dwell_on) && dwell_on >= 0.0 &&
         std::isfinite(dwell_off) && dwell_off >= 0.0;
}

ComplianceSupervisor::ComplianceSupervisor(const SupervisorSettings& settings, int max_events)
    : settings_(settings), events_(static_cast<std::size_t>(max_events > 0 ? max_events : 1)) {}

void ComplianceSupervisor::reset() {
  behaviour_ = Behaviour::kConstrained;
  above_time_ = 0.0;
  below_time_ = 0.0;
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
  below_time_ = e_q < settings_.release ? below_time_ + dt : 0.0;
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
