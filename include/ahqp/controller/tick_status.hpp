// Outcome channels of the controller: what a tick found, and why a call was refused.
#pragma once

#include <string_view>

namespace ahqp::controller {

/// What one tick found. Every status other than kOk and kSolverIterationLimit means the safe state
/// is latched: q̇_d = 0, q_d held at the last safe value, τ = K_qp (q_d − q) − K_qd q̇ + g(q)
/// (with the last finite measurement standing in for a non-finite one), then saturated and
/// rate-limited like every command. The latch holds until Controller::reset().
enum class TickStatus {
  kOk = 0,
  kSolverIterationLimit,   ///< the solver hit its cap; its best point was used (not latched)
  kNonFiniteMeasurement,   ///< NaN or ±Inf in the measured q or q̇
  kMeasurementOutOfRange,  ///< measured q outside the range (plus margin) or |q̇| implausible
  kSolverFailed,           ///< the assembled problem was invalid (a NaN target or gain, ...)
  kNonFiniteCommand,       ///< a NaN or ±Inf reference or torque was produced
  kSafeStateHeld,          ///< a fault latched on an earlier tick; still in the safe state
};

std::string_view to_string(TickStatus status);

/// True for the statuses that latch (or hold) the safe state.
inline bool is_fault(TickStatus status) {
  return status != TickStatus::kOk && status != TickStatus::kSolverIterationLimit;
}

/// A controller call that was misused (sizes, settings). Setup functions throw
/// std::invalid_argument with this text; per-tick functions return it.
enum class ControllerError {
  kNone = 0,
  kSizeMismatch,  ///< a vector does not have n entries
  kBadGain,       ///< a gain is negative or not finite
  kBadSettings,   ///< other settings out of range (Δt ≤ 0, supervisor thresholds, …)
  kNotClassical,  ///< a Cartesian reference given to a controller of the augmented layout
};

std::string_view to_string(ControllerError error);

}  // namespace ahqp::controller
