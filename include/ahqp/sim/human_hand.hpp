// The person's hand in the scenarios: a scripted trajectory coupled to a point on the robot by a
// spring-damper, active between a grasp and a release time, with a force limit. No MuJoCo here.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace ahqp::sim {

/// A point of the hand's scripted path at time t (s).
struct HandWaypoint {
  double t = 0.0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< m, in W (or relative, see HumanHandSettings)
};

/// How the hand moves between waypoints.
enum class HandInterpolation {
  kLinear,  ///< constant velocity on each segment
  kSmooth,  ///< minimum-jerk quintic on each segment: zero velocity and acceleration at waypoints
};

/// Defaults: docs/simulation.md, "Human interaction model".
struct HumanHandSettings {
  /// Times strictly increasing; before the first and after the last the hand rests there.
  std::vector<HandWaypoint> waypoints;
  /// When true, waypoint positions are offsets from the robot point's position at the grasp time
  /// (so the grasp starts without a jump); when false they are positions in W.
  bool relative_to_grasp = true;
  HandInterpolation interpolation = HandInterpolation::kSmooth;
  /// Stiffness of the coupling, N/m (human arm: about 200–1000 N/m).
  double stiffness = 500.0;
  /// Damping of the coupling, N·s/m.
  double damping = 30.0;
  /// The spring acts for grasp_time <= t < release_time.
  double grasp_time = 0.0;
  double release_time = std::numeric_limits<double>::infinity();
  /// Largest force norm the person exerts, N (the force is scaled down to it).
  double force_limit = 60.0;

  /// The first problem found, naming the field; empty when valid.
  std::string validate() const;
};

/// The hand and its state (the position latched at the grasp). Real-time calls: force(),
/// hand_position(), hand_velocity() never allocate or throw.
class HumanHand {
 public:
  /// Throws std::invalid_argument with validate()'s message when the settings are invalid.
  explicit HumanHand(HumanHandSettings settings);

  const HumanHandSettings& settings() const { return settings_; }
  /// Forgets the latched grasp origin (for a new run).
  void reset();
  bool grasping(double t) const;

  /// Force on the robot (N, in W) at time t, from the robot point's position p and velocity v
  /// (W): f = k (p_h(t) − p) − d (v − v_h(t)), its norm saturated at force_limit; zero outside
  /// the grasp. The first call at or after the grasp time latches the origin of relative paths.
  Eigen::Vector3d force(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& v);

  /// The scripted hand position and velocity at t (W; relative paths need the latched origin).
  Eigen::Vector3d hand_position(double t) const;
  Eigen::Vector3d hand_velocity(double t) const;

 private:
  /// Offset (or position) along the path and its time derivative.
  void path(double t, Eigen::Vector3d& p, Eigen::Vector3d& v) const;

  HumanHandSettings settings_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  bool origin_latched_ = false;
};

}  // namespace ahqp::sim
