// A rigid payload carried at the flange (like libfranka's setLoad).
#pragma once

#include <Eigen/Core>

namespace ahqp::robot {

struct Payload {
  double mass = 0.0;                                  ///< kg, >= 0
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< m, in the flange frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< kg·m² about the COM, flange axes
};

/// What is wrong with a payload, if anything.
enum class PayloadError {
  none,
  not_finite,             ///< a NaN or infinite entry
  negative_mass,          ///< mass < 0
  inertia_not_symmetric,  ///< |I − Iᵀ| > 1e-12 (relative)
  inertia_not_physical,   ///< I not positive semidefinite or violating the triangle inequality
  bad_ramp_time,          ///< a ramp time that is negative or not finite (Controller::set_payload)
};

const char* to_string(PayloadError error);

/// Checks a payload; no allocation.
PayloadError validate(const Payload& payload);

/// The payload a fraction s ∈ [0, 1] of the way from `from` to `to`: the mixture (1 − s)·from +
/// s·to, linear in all ten inertial parameters (mass, first moment mass · COM, and the inertia
/// about the flange origin), so its gravity torque and its mass-matrix term are linear in s too,
/// and physical. Exactly `from` for s ≤ 0 and `to` for s ≥ 1. No allocation.
Payload interpolate(const Payload& from, const Payload& to, double s);

}  // namespace ahqp::robot
