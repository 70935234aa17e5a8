// A stiff wall as a penalty force on a point of the robot: a half-space with a given stiffness
// (N/m) and damping, for contacts whose stiffness must be known exactly (issue 6: 10² to 10⁵ N/m),
// which MuJoCo's soft contacts do not state in N/m. No MuJoCo here.
#pragma once

#include <Eigen/Core>

#include <string>

namespace ahqp::sim {

struct SpringWallSettings {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< a point of the wall surface, W
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< outward normal (free side), W, non-zero
  double stiffness = 1e4;                             ///< N/m, > 0
  double damping = 0.0;                               ///< N·s/m, >= 0

  /// The first problem found, naming the field; empty when valid.
  std::string validate() const;
};

/// Real-time calls (force, penetration) never allocate or throw.
class SpringWall {
 public:
  /// Throws std::invalid_argument with validate()'s message when the settings are invalid.
  explicit SpringWall(const SpringWallSettings& settings);

  const SpringWallSettings& settings() const { return settings_; }
  /// Depth of p behind the surface (m, > 0 inside the wall).
  double penetration(const Eigen::Vector3d& p) const;
  /// Force on the point (N, W): n max(0, k δ − d (v · n)) when δ > 0, else zero. The wall
  /// only pushes, never pulls.
  Eigen::Vector3d force(const Eigen::Vector3d& p, const Eigen::Vector3d& v) const;

 private:
  SpringWallSettings settings_;
  Eigen::Vector3d unit_normal_;
};

}  // namespace ahqp::sim
