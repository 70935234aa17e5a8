#include <ahqp/sim/human_hand.hpp>

#include <algorithm>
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
  } else if (!(max_lag > 0.0) || !std::isfinite(max_lag)) {
    out << "HumanHandSettings.max_lag: " << max_lag << ", expected a finite lag > 0 m";
  } else if (!(max_push >= 0.0) || !std::isfinite(max_push)) {
    out << "HumanHandSettings.max_push: " << max_push << ", expected a finite force >= 0 N";
  } else if (max_push > 0.0 && !(stiffness > 0.0)) {
    out << "HumanHandSettings.max_push: " << max_push << " needs a stiffness > 0 N/m";
  } else if (!(relax_time > 0.0)) {
    out << "HumanHandSettings.relax_time: " << relax_time
        << ", expected a time constant > 0 s (inf: no relaxation)";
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
  path_end_time_ = -1.0;
  path_time_ = 0.0;
  last_t_ = 0.0;
  relax_offset_.setZero();
  set_point_velocity_.setZero();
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
  const bool easing = settings_.model == HandModel::kEasing;
  path(easing ? path_time_ : t, p, v);
  if (easing) p += relax_offset_;
  return settings_.relative_to_grasp ? Eigen::Vector3d(origin_ + p) : p;
}

Eigen::Vector3d HumanHand::hand_velocity(double t) const {
  if (settings_.model == HandModel::kEasing) return set_point_velocity_;
  Eigen::Vector3d p, v;
  path(t, p, v);
  return v;
}

void HumanHand::advance_easing(double t, const Eigen::Vector3d& p) {
  const double dt = std::max(0.0, t - last_t_);
  last_t_ = t;
  const double end = settings_.waypoints.back().t;
  // The person advances along the path as fast as the tool keeps up: at a lag of max_lag they
  // wait for the robot, with the tool on the set point they go at the path's own pace.
  const Eigen::Vector3d lag = hand_position(t) - p;
  const double max_lag =
      settings_.max_push > 0.0 ? settings_.max_push / settings_.stiffness : settings_.max_lag;
  const double rate = std::clamp(1.0 - lag.norm() / max_lag, 0.0, 1.0);
  Eigen::Vector3d path_p, path_v;
  if (path_time_ < end) {
    path_time_ = std::min(end, path_time_ + rate * dt);
    path(path_time_, path_p, path_v);
    set_point_velocity_ = rate * path_v;
    if (path_time_ >= end) path_end_time_ = t;
    return;
  }
  if (path_end_time_ < 0.0) path_end_time_ = t;
  // Done: the set point follows the tool (the person eases off once the tool is there).
  const Eigen::Vector3d before = relax_offset_;
  if (std::isfinite(settings_.relax_time)) {
    relax_offset_ -= (1.0 - std::exp(-dt / settings_.relax_time)) * lag;
  }
  set_point_velocity_ =
      dt > 0.0 ? Eigen::Vector3d((relax_offset_ - before) / dt) : Eigen::Vector3d::Zero();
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
    path_time_ = t;
    last_t_ = t;
    relax_offset_.setZero();
    set_point_velocity_.setZero();
  }
  if (settings_.model == HandModel::kEasing) {
    advance_easing(t, p);
  } else if (path_end_time_ < 0.0 && t >= settings_.waypoints.back().t) {
    path_end_time_ = std::max(settings_.waypoints.back().t, settings_.grasp_time);
  }
  Eigen::Vector3d f =
      settings_.stiffness * (hand_position(t) - p) - settings_.damping * (v - hand_velocity(t));
  const double norm = f.norm();
  if (norm > settings_.force_limit) f *= settings_.force_limit / norm;
  return f;
}

}  // namespace ahqp::sim
