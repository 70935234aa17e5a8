#include <ahqp/faults/fault_schedule.hpp>

#include <algorithm>
#include <cmath>

namespace ahqp::faults {

std::string_view to_string(FaultScheduleError error) {
  switch (error) {
    case FaultScheduleError::kNone:
      return "none";
    case FaultScheduleError::kCapacityExceeded:
      return "capacity_exceeded";
    case FaultScheduleError::kBadEvent:
      return "bad_event";
  }
  return "unknown";
}

FaultSchedule::FaultSchedule(int capacity, int num_joints)
    : capacity_(std::max(capacity, 0)), num_joints_(num_joints) {
  events_.reserve(static_cast<std::size_t>(capacity_));
}

FaultScheduleError FaultSchedule::add(const FaultEvent& event) {
  const bool joint_ok = event.joint >= 0 && event.joint < num_joints_;
  const bool measured_entry = event.kind == FaultKind::kNaN || event.kind == FaultKind::kInf;
  if (event.start_tick < 0 || event.duration_ticks < 1 || (measured_entry && !joint_ok) ||
      (event.kind == FaultKind::kStale && event.duration_ticks > kMaxStaleTicks) ||
      (event.kind == FaultKind::kNoise &&
       !(std::isfinite(event.value) && event.value >= 0.0 &&
         std::isfinite(event.velocity_noise_ratio) && event.velocity_noise_ratio >= 0.0)) ||
      (event.kind == FaultKind::kInf && std::isnan(event.value))) {
    return FaultScheduleError::kBadEvent;
  }
  if (size() >= capacity_) return FaultScheduleError::kCapacityExceeded;
  events_.push_back(event);
  return FaultScheduleError::kNone;
}

FaultEvent random_fault_event(FaultKind kind, long first_tick, long last_tick, int num_joints,
                              SeededRandom& random, const RandomFaultSettings& settings) {
  FaultEvent event;
  event.kind = kind;
  event.start_tick = random.uniform_int(first_tick, last_tick);
  event.channel = random.bernoulli(0.5) ? MeasuredChannel::kPosition : MeasuredChannel::kVelocity;
  event.joint = static_cast<int>(random.uniform_int(0, num_joints - 1));
  switch (kind) {
    case FaultKind::kNaN:
      event.duration_ticks = static_cast<int>(random.uniform_int(1, 3));
      break;
    case FaultKind::kInf:
      event.duration_ticks = static_cast<int>(random.uniform_int(1, 3));
      event.value = random.bernoulli(0.5) ? 1.0 : -1.0;
      break;
    case FaultKind::kStale:
      event.duration_ticks = static_cast<int>(random.uniform_int(1, kMaxStaleTicks));
      break;
    case FaultKind::kNoise:
      event.duration_ticks = static_cast<int>(random.uniform_int(1, settings.noise_ticks_max));
      event.value = random.uniform(settings.noise_stddev_min, settings.noise_stddev_max);
      break;
    case FaultKind::kDroppedCommand:
      event.duration_ticks = static_cast<int>(random.uniform_int(1, settings.dropped_ticks_max));
      break;
  }
  return event;
}

}  // namespace ahqp::faults
