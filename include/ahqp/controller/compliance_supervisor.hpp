// The compliance supervisor: switches between the constrained and the free behaviour from the
// joint error e_q = ‖q − q_d‖∞ with a threshold, a hysteresis and dwell times (Section V-A).
#pragma once

#include <string_view>
#include <vector>

namespace ahqp::controller {

enum class Behaviour {
  kConstrained = 0,  ///< the target task(s) bind x_d: short disturbances are rejected
  kFree,             ///< the target task(s) are faded out: x_d yields to a steady push
};

std::string_view to_string(Behaviour behaviour);

/// Defaults and their derivation: docs/controller.md, "Compliance supervisor".
struct SupervisorSettings {
  bool enabled = true;
  double threshold = 0.012;  ///< rad: e_q above this for dwell_on → free
  double release = 0.004;    ///< rad (< threshold): e_q below this for dwell_off → constrained
  double dwell_on = 0.25;    ///< s
  double dwell_off = 0.4;    ///< s
  /// True when the thresholds are finite, 0 ≤ release < threshold and the dwells ≥ 0.
  bool valid() const;
};

/// A switch, with its time (s since the controller's reset) and the e_q that triggered it.
struct SwitchEvent {
  double t = 0.0;
  Behaviour to = Behaviour::kConstrained;
  double e_q = 0.0;
};

/// Holds the behaviour and the switch history (a ring of `max_events`, sized at construction).
class ComplianceSupervisor {
 public:
  explicit ComplianceSupervisor(const SupervisorSettings& settings = {}, int max_events = 256);

  /// Advances by dt with the tick's e_q at time t; returns true when the behaviour switched.
  /// Never allocates.
  bool update(double t, double dt, double e_q);
  /// Back to constrained with the dwell timers cleared and the history kept.
  void reset();

  Behaviour behaviour() const { return behaviour_; }
  /// Switches since construction (may exceed the ring's size; the oldest are overwritten).
  int num_events() const { return num_events_; }
  /// Event k (0: the oldest kept). k < min(num_events(), max_events).
  const SwitchEvent& event(int k) const;
  int max_events() const { return static_cast<int>(events_.size()); }

  SupervisorSettings& settings() { return settings_; }
  const SupervisorSettings& settings() const { return settings_; }

 private:
  SupervisorSettings settings_;
  Behaviour behaviour_ = Behaviour::kConstrained;
  double above_time_ = 0.0;  // time e_q has stayed above the threshold
  double below_time_ = 0.0;  // time e_q has stayed below the release level
  std::vector<SwitchEvent> events_;
  int num_events_ = 0;
};

}  // namespace ahqp::controller
