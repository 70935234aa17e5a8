// Short disturbance pushes: a force of a given profile, direction, peak and duration. No MuJoCo.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace ahqp::sim {

enum class ImpulseProfile {
  kRectangle,  ///< constant peak force over the duration: impulse = F T
  kHalfSine,   ///< F sin(π (t − t0) / T): impulse = 2 F T / π
};

/// The largest push a scenario or the soak may script (peak force, N). Twice the largest
/// quasi-static contact force ISO/TS 15066 (Table A.2) allows for any body region (220 N,
/// thighs and knees; transient contacts may reach twice the quasi-static value) is 440 N: a
/// larger push is a collision, not an interaction the controller is meant to ride out, and it
/// is refused rather than simulated (docs/scenarios.md).
inline constexpr double kMaxPushMagnitude = 500.0;

/// One push.
struct ForceImpulse {
  double start_time = 0.0;                               ///< s
  double duration = 0.1;                                 ///< s, > 0
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< normalised on use, non-zero
  double magnitude = 10.0;  ///< peak force, N, in [0, kMaxPushMagnitude]
  ImpulseProfile profile = ImpulseProfile::kHalfSine;

  /// The first problem found, naming the field; empty when valid.
  std::string validate() const;
  /// Force (N, W) at time t: zero outside [start_time, start_time + duration).
  Eigen::Vector3d force(double t) const;
  /// ∫ force dt over the push (N·s, W), from the profile's closed form.
  Eigen::Vector3d impulse() const;
};

/// A sequence of pushes; the forces of overlapping pushes add.
class DisturbanceSchedule {
 public:
  DisturbanceSchedule() = default;
  /// Throws std::invalid_argument naming the push (index) and field when one is invalid.
  explicit DisturbanceSchedule(std::vector<ForceImpulse> impulses);

  const std::vector<ForceImpulse>& impulses() const { return impulses_; }
  /// Sum of the pushes' forces at t (N, W). Never allocates.
  Eigen::Vector3d force(double t) const;

 private:
  std::vector<ForceImpulse> impulses_;
};

}  // namespace ahqp::sim
