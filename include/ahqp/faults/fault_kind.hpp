// The kinds of fault that can be injected into a run, and where a measurement fault lands.
#pragma once

#include <string_view>

namespace ahqp::faults {

/// A fault injected between the controller and the robot (sensor and link faults) or into the
/// plant (physical faults, see plant_fault.hpp).
enum class FaultKind {
  kNaN = 0,        ///< one measured value reads NaN for the event's ticks
  kInf,            ///< one measured value reads +Inf or −Inf (the sign of the event's value)
  kStale,          ///< the whole measurement (q, q̇, t) repeats the last one for 1–20 ticks
  kNoise,          ///< extra zero-mean Gaussian noise on every measured q and q̇
  kDroppedCommand  ///< the robot keeps applying the previous torque (a lost packet)
};

inline constexpr int kNumFaultKinds = 5;

std::string_view to_string(FaultKind kind);

/// Which measured vector a NaN or Inf lands in.
enum class MeasuredChannel {
  kPosition = 0,  ///< q
  kVelocity,      ///< q̇
};

std::string_view to_string(MeasuredChannel channel);

}  // namespace ahqp::faults
