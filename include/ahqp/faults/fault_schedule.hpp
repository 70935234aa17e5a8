// When and where faults are injected: a list of events in control ticks, built by hand or drawn
// from a seed, with a capacity fixed at setup.
#pragma once

#include <ahqp/faults/fault_kind.hpp>
#include <ahqp/faults/seeded_random.hpp>

#include <cstdint>
#include <string_view>
#include <vector>

namespace ahqp::faults {

/// One fault. It is active on ticks [start_tick, start_tick + duration_ticks). A tick is one
/// read_state() / write_torque() pair of the decorated robot, counted from 0.
struct FaultEvent {
  FaultKind kind = FaultKind::kNaN;
  long start_tick = 0;
  int duration_ticks = 1;
  MeasuredChannel channel = MeasuredChannel::kPosition;  ///< kNaN, kInf only
  int joint = 0;                                         ///< kNaN, kInf only (0-based)
  /// kInf: the sign of the injected infinity (≥ 0: +Inf). kNoise: the standard deviation, rad for
  /// q; q̇ gets `value * velocity_noise_ratio` rad/s. Unused otherwise.
  double value = 1.0;
  double velocity_noise_ratio = 10.0;

  bool active(long tick) const { return tick >= start_tick && tick < start_tick + duration_ticks; }
};

/// Says that a schedule call was misused; nothing changed when it is not kNone.
enum class FaultScheduleError {
  kNone = 0,
  kCapacityExceeded,  ///< more events than the capacity given at construction
  kBadEvent,          ///< negative start, duration < 1, stale longer than 20 ticks, bad joint, …
};

std::string_view to_string(FaultScheduleError error);

/// The longest stale run a real robot's link produces before its own watchdog fires.
inline constexpr int kMaxStaleTicks = 20;

/// The events of a run. Construction reserves `capacity` events; add() and clear() never
/// allocate.
class FaultSchedule {
 public:
  explicit FaultSchedule(int capacity = 64, int num_joints = 7);

  /// Appends an event after checking it (kBadEvent) and the capacity (kCapacityExceeded).
  FaultScheduleError add(const FaultEvent& event);
  void clear() { events_.clear(); }

  int size() const { return static_cast<int>(events_.size()); }
  int capacity() const { return capacity_; }
  int num_joints() const { return num_joints_; }
  const FaultEvent& event(int k) const { return events_[static_cast<std::size_t>(k)]; }
  const std::vector<FaultEvent>& events() const { return events_; }

 private:
  int capacity_;
  int num_joints_;
  std::vector<FaultEvent> events_;
};

/// How random_fault_event() draws.
struct RandomFaultSettings {
  double noise_stddev_min = 1e-4;  ///< rad
  double noise_stddev_max = 2e-3;  ///< rad
  int noise_ticks_max = 500;
  int dropped_ticks_max = 5;  ///< consecutive lost command packets
};

/// One event of `kind` starting at a tick drawn in [first_tick, last_tick]; the channel, joint,
/// sign, duration (stale: 1 to kMaxStaleTicks) and noise level are drawn from `random` too.
FaultEvent random_fault_event(FaultKind kind, long first_tick, long last_tick, int num_joints,
                              SeededRandom& random, const RandomFaultSettings& settings = {});

}  // namespace ahqp::faults
