#include <ahqp/sim/spring_wall.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ahqp::sim {

std::string SpringWallSettings::validate() const {
  std::ostringstream out;
  if (!point.allFinite()) {
    out << "SpringWallSettings.point: expected a finite point";
  } else if (!normal.allFinite() || normal.norm() < 1e-12) {
    out << "SpringWallSettings.normal: expected a finite non-zero vector";
  } else if (!(stiffness > 0.0) || !std::isfinite(stiffness)) {
    out << "SpringWallSettings.stiffness: " << stiffness << ", expected a finite value > 0 N/m";
  } else if (!(damping >= 0.0) || !std::isfinite(damping)) {
    out << "SpringWallSettings.damping: " << damping << ", expected a finite value >= 0 N·s/m";
  }
  return out.str();
}

SpringWall::SpringWall(const SpringWallSettings& settings) : settings_(settings) {
  const std::string problem = settings_.validate();
  if (!problem.empty()) throw std::invalid_argument(problem);
  unit_normal_ = settings_.normal.normalized();
}

double SpringWall::penetration(const Eigen::Vector3d& p) const {
  return (settings_.point - p).dot(unit_normal_);
}

Eigen::Vector3d SpringWall::force(const Eigen::Vector3d& p, const Eigen::Vector3d& v) const {
  const double depth = penetration(p);
  if (depth <= 0.0) return Eigen::Vector3d::Zero();
  const double push =
      std::max(0.0, settings_.stiffness * depth - settings_.damping * v.dot(unit_normal_));
  return push * unit_normal_;
}

}  // namespace ahqp::sim
