// Checks of a flange payload.
#include <ahqp/robot/payload.hpp>

#include "parallel_axis.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace ahqp::robot {

const char* to_string(PayloadError error) {
  switch (error) {
    case PayloadError::none:
      return "none";
    case PayloadError::not_finite:
      return "not_finite";
    case PayloadError::negative_mass:
      return "negative_mass";
    case PayloadError::inertia_not_symmetric:
      return "inertia_not_symmetric";
    case PayloadError::inertia_not_physical:
      return "inertia_not_physical";
    case PayloadError::bad_ramp_time:
      return "bad_ramp_time";
  }
  return "unknown";
}

PayloadError validate(const Payload& payload) {
  if (!std::isfinite(payload.mass) || !payload.com.allFinite() || !payload.inertia.allFinite()) {
    return PayloadError::not_finite;
  }
  if (payload.mass < 0.0) return PayloadError::negative_mass;
  const double scale = 1.0 + payload.inertia.cwiseAbs().maxCoeff();
  if ((payload.inertia - payload.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    return PayloadError::inertia_not_symmetric;
  }
  // Principal moments must be >= 0 and satisfy the triangle inequality (a real mass distribution).
  const Eigen::Vector3d moments =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(payload.inertia, Eigen::EigenvaluesOnly)
          .eigenvalues();
  const double tolerance = 1e-12 * scale;
  if (moments.minCoeff() < -tolerance) return PayloadError::inertia_not_physical;
  if (moments(0) + moments(1) < moments(2) - tolerance) return PayloadError::inertia_not_physical;
  return PayloadError::none;
}

Payload interpolate(const Payload& from, const Payload& to, double s) {
  if (s <= 0.0) return from;
  if (s >= 1.0) return to;
  // Linear in all ten inertial parameters (mass, first moment, inertia about the flange origin),
  // the mixture of the two loads: a convex combination of physical loads is physical.
  Payload p;
  p.mass = (1.0 - s) * from.mass + s * to.mass;
  const Eigen::Vector3d moment = (1.0 - s) * from.mass * from.com + s * to.mass * to.com;
  p.com = p.mass > 0.0 ? Eigen::Vector3d(moment / p.mass)
                       : Eigen::Vector3d((1.0 - s) * from.com + s * to.com);
  // About the flange origin, i.e. at offset com from each COM.
  const Eigen::Matrix3d origin =
      (1.0 - s) * detail::shifted_inertia(from.mass, from.inertia, from.com) +
      s * detail::shifted_inertia(to.mass, to.inertia, to.com);
  const Eigen::Matrix3d inertia =
      origin - detail::shifted_inertia(p.mass, Eigen::Matrix3d::Zero(), p.com);
  p.inertia = 0.5 * (inertia + inertia.transpose());
  return p;
}

}  // namespace ahqp::robot
