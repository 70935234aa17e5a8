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

/// How the person behaves (docs/simulation.md, "Human interaction model").
enum class HandModel {
  /// Open loop: the hand follows its scripted path whatever the robot does, and the spring-damper
  /// between hand and tool pulls as hard as the lag asks (up to force_limit).
  kSpring,
  /// A person who eases off: the hand advances along its path only as fast as the tool keeps up
  /// (rate 1 − lag / max_lag, clamped to [0, 1]: at a lag of max_lag the person waits; max_lag is
  /// max_push / stiffness when max_push is given), and once
  /// the path is done the hand's set point follows the tool with time constant relax_time (the
  /// person stops pushing once the tool is there).
  kEasing,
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
  HandModel model = HandModel::kSpring;
  /// kEasing: the lag (m, set point to tool) at which the person stops advancing along the path.
  double max_lag = 0.05;
  /// kEasing: when > 0 (N), the person waits at the lag max_push / stiffness instead: they push
  /// with at most this much force whatever their arm's stiffness (with max_lag alone a softer arm
  /// waited at k · max_lag, below what makes the robot yield, and a stiffer one pushed harder).
  double max_push = 0.0;
  /// kEasing: after the path's last waypoint, the set point follows the tool with this time
  /// constant (s; infinity: the person keeps holding the last waypoint).
  double relax_time = 1.0;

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

  /// The hand's set point and its velocity at t (W; relative paths need the latched origin). For
  /// kSpring the scripted path at t; for kEasing the set point of the last force() call (t is
  /// not used: the set point depends on how the robot followed).
  Eigen::Vector3d hand_position(double t) const;
  Eigen::Vector3d hand_velocity(double t) const;

  /// When the person's path was completed (s): the last waypoint's time for kSpring once a
  /// force() call has reached it, the time the eased path reached it for kEasing; negative
  /// while it has not been (or outside a grasp).
  double path_end_time() const { return path_end_time_; }

 private:
  /// Offset (or position) along the path and its time derivative.
  void path(double t, Eigen::Vector3d& p, Eigen::Vector3d& v) const;
  /// kEasing: advances the path time and the relaxation to time t with the tool at p.
  void advance_easing(double t, const Eigen::Vector3d& p);

  HumanHandSettings settings_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  bool origin_latched_ = false;
  double path_end_time_ = -1.0;
  // kEasing state: the path time reached, the time of the last call, the relaxation offset of the
  // set point from the path, and the set point's velocity.
  double path_time_ = 0.0;
  double last_t_ = 0.0;
  Eigen::Vector3d relax_offset_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d set_point_velocity_ = Eigen::Vector3d::Zero();
};

}  // namespace ahqp::sim
