#include <ahqp/sim/human_hand.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ahqp::sim {

std::string HumanHandSettings::validate() const {
  std::ostringstream out;
  if (waypoints.empty()) {
    out << "HumanHandSettings.waypoints: empty, expected at least one waypoint";
    return out.str();
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (!std::isfinite(waypoints[i].t) || !waypoints[i].p.allFinite()) {
      out << "HumanHandSettings.waypoints[" << i << "]: non-finite time or position";
      return out.str();
    }
    if (i > 0 && !(waypoints[i].t > waypoints[i - 1].t)) {
      out << "HumanHandSettings.waypoints[" << i << "].t: " << waypoints[i].t
          << ", expected a time after waypoint " << i - 1 << " (" << waypoints[i - 1].t << ")";
      return out.str();
    }
  }
  if (!(stiffness >= 0.0) || !std::isfinite(stiffness)) {
    out << "HumanHandSettings.stiffness: " << stiffness << ", expected finite >= 0 N/m";
  } else if (!(damping >= 0.0) || !std::isfinite(damping)) {
    out << "HumanHandSettings.damping: " << damping << ", expected finite >= 0 N·s/m";
  } else if (!std::isfinite(grasp_time)) {
    out << "HumanHandSettings.grasp_time: " << grasp_time << ", expected a finite time";
  } else if (!(release_time > grasp_time)) {
    out << "HumanHandSettings.release_time: " << release_time << ", expected after grasp_time ("
        << grasp_time << ")";
  } else if (!(force_limit >= 0.0)) {
    out << "HumanHandSettings.force_limit: " << force_limit << ", expected >= 0 N";
  }
  return out.str();
}

HumanHand::HumanHand(HumanHandSettings settings) : settings_(std::move(settings)) {
  const std::string problem = settings_.validate();
  if (!problem.empty()) throw std::invalid_argument(problem);
}

void HumanHand::reset() {
  origin_.setZero();
  origin_latched_ = false;
}

bool HumanHand::grasping(double t) const {
  return t >= settings_.grasp_time && t < settings_.release_time;
}

void HumanHand::path(double t, Eigen::Vector3d& p, Eigen::Vector3d& v) const {
  const std::vector<HandWaypoint>& w = settings_.waypoints;
  v.setZero();
  if (t <= w.front().t) {
    p = w.front().p;
    return;
  }
  if (t >= w.back().t) {
    p = w.back().p;
    return;
  }
  std::size_t k = 1;
  while (w[k].t <= t) ++k;  // w[k-1].t <= t < w[k].t
  const double T = w[k].t - w[k - 1].t;
  const double s = (t - w[k - 1].t) / T;
  double shape = s, dshape = 1.0 / T;
  if (settings_.interpolation == HandInterpolation::kSmooth) {
    // Minimum-jerk blend 10 s³ − 15 s⁴ + 6 s⁵ and its time derivative.
    shape = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    dshape = 30.0 * s * s * (1.0 - s) * (1.0 - s) / T;
  }
  const Eigen::Vector3d delta = w[k].p - w[k - 1].p;
  p = w[k - 1].p + shape * delta;
  v = dshape * delta;
}

Eigen::Vector3d HumanHand::hand_position(double t) const {
  Eigen::Vector3d p, v;
  path(t, p, v);
  return settings_.relative_to_grasp ? Eigen::Vector3d(origin_ + p) : p;
}

Eigen::Vector3d HumanHand::hand_velocity(double t) const {
  Eigen::Vector3d p, v;
  path(t, p, v);
  return v;
}

Eigen::Vector3d HumanHand::force(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  if (!grasping(t)) return Eigen::Vector3d::Zero();
  if (!origin_latched_) {
    // The offset path starts at the point where the robot is grasped, minus the path's own
    // offset at that instant, so that the spring is relaxed at the grasp.
    Eigen::Vector3d path_p, path_v;
    path(t, path_p, path_v);
    origin_ = p - path_p;
    origin_latched_ = true;
  }
  Eigen::Vector3d f =
      settings_.stiffness * (hand_position(t) - p) - settings_.damping * (v - hand_velocity(t));
  const double norm = f.norm();
  if (norm > settings_.force_limit) f *= settings_.force_limit / norm;
  return f;
}

}  // namespace ahqp::sim
