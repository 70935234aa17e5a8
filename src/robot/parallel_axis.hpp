// The parallel-axis theorem, shared by the payload merge (robot_data.cpp) and the payload mixture
// (payload.cpp). Internal to the robot layer.
#pragma once

#include <Eigen/Core>

namespace ahqp::robot::detail {

/// Inertia about a point at offset d from the COM of a body of `mass` with `inertia_com`.
inline Eigen::Matrix3d shifted_inertia(double mass, const Eigen::Matrix3d& inertia_com,
                                       const Eigen::Vector3d& d) {
  return inertia_com + mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

}  // namespace ahqp::robot::detail
