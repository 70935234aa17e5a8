// A rigid payload carried at the flange (like libfranka's setLoad).
#pragma once

#include <Eigen/Core>

namespace ahqp::robot {

struct Payload {
  double mass = 0.0;                                       ///< kg, >= 0
  Eigen::Vector3d com = Eigen::Vector3d::Zero();           ///< m, in the flange frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();       ///< kg·m² about the COM, flange axes
};

}  // namespace ahqp::robot
