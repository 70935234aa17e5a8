#include <ahqp/sim/force_impulse.hpp>

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace ahqp::sim {

std::string ForceImpulse::validate() const {
  std::ostringstream out;
  if (!std::isfinite(start_time)) {
    out << "start_time: " << start_time << ", expected a finite time";
  } else if (!(duration > 0.0) || !std::isfinite(duration)) {
    out << "duration: " << duration << ", expected a finite time > 0 s";
  } else if (!direction.allFinite() || direction.norm() < 1e-12) {
    out << "direction: expected a finite non-zero vector";
  } else if (!(magnitude >= 0.0) || !std::isfinite(magnitude)) {
    out << "magnitude: " << magnitude << ", expected a finite force >= 0 N";
  } else if (magnitude > kMaxPushMagnitude) {
    out << "magnitude: " << magnitude << " N, expected at most " << kMaxPushMagnitude
        << " N (a larger push is a collision, not an interaction)";
  }
  return out.str();
}

Eigen::Vector3d ForceImpulse::force(double t) const {
  const double s = t - start_time;
  if (s < 0.0 || s >= duration) return Eigen::Vector3d::Zero();
  double shape = 1.0;
  if (profile == ImpulseProfile::kHalfSine) shape = std::sin(std::numbers::pi * s / duration);
  return (magnitude * shape / direction.norm()) * direction;
}

Eigen::Vector3d ForceImpulse::impulse() const {
  const double area = profile == ImpulseProfile::kRectangle
                          ? magnitude * duration
                          : 2.0 * magnitude * duration / std::numbers::pi;
  return (area / direction.norm()) * direction;
}

DisturbanceSchedule::DisturbanceSchedule(std::vector<ForceImpulse> impulses)
    : impulses_(std::move(impulses)) {
  for (std::size_t i = 0; i < impulses_.size(); ++i) {
    const std::string problem = impulses_[i].validate();
    if (!problem.empty()) {
      throw std::invalid_argument("disturbance impulse " + std::to_string(i) + ": " + problem);
    }
  }
}

Eigen::Vector3d DisturbanceSchedule::force(double t) const {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const ForceImpulse& impulse : impulses_) total += impulse.force(t);
  return total;
}

}  // namespace ahqp::sim
