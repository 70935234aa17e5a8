// A robot::RobotInterface decorator that injects sensor and link faults from a FaultSchedule into
// the measurements and commands that pass between a controller and another robot interface.
#pragma once

#include <ahqp/faults/fault_kind.hpp>
#include <ahqp/faults/fault_schedule.hpp>
#include <ahqp/faults/seeded_random.hpp>
#include <ahqp/robot/robot_interface.hpp>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ahqp::faults {

/// Decorates `robot` (not owned; it must outlive this object). Each tick is one read_state()
/// followed by one write_torque(); the tick counter advances in write_torque(). On a tick where
/// events are active:
/// - kStale: read_state() returns the last state it returned before the event (q, q̇ and t);
/// - kNoise: adds N(0, σ²) to each q_i and N(0, (σ·ratio)²) to each q̇_i (seeded);
/// - kNaN / kInf: overwrites the event's one entry (after stale and noise);
/// - kDroppedCommand: write_torque() forwards the last torque it forwarded instead of the new one
///   (the plant still advances one period), as a Panda does after a lost packet.
/// Only the constructor allocates; read_state() and write_torque() never allocate, throw, lock or
/// print.
class FaultyRobot final : public robot::RobotInterface {
 public:
  FaultyRobot(robot::RobotInterface& robot, FaultSchedule schedule, std::uint64_t noise_seed = 1);

  int num_joints() const override { return robot_.num_joints(); }
  const std::vector<std::string>& joint_names() const override { return robot_.joint_names(); }
  double period() const override { return robot_.period(); }

  robot::RobotInterfaceStatus read_state(robot::RobotState& state) override;
  robot::RobotInterfaceStatus write_torque(double t,
                                           const Eigen::Ref<const Eigen::VectorXd>& tau) override;

  /// Starts again at tick 0 with the same schedule and noise seed (forgets the held state and
  /// torque, zeroes the counters). Does not reset the decorated robot. Never allocates.
  void reset();
  /// Replaces the schedule (same or smaller capacity: never allocates) and resets.
  void set_schedule(const FaultSchedule& schedule);

  const FaultSchedule& schedule() const { return schedule_; }
  long tick() const { return tick_; }
  /// Events that have become active so far (each counted once, on its first tick).
  int events_started() const { return events_started_; }
  /// Ticks on which a fault of `kind` altered a measurement or a command.
  long faulty_ticks(FaultKind kind) const { return faulty_ticks_[static_cast<std::size_t>(kind)]; }
  /// The torque forwarded to the decorated robot by the last write_torque().
  const Eigen::VectorXd& forwarded_torque() const { return forwarded_tau_; }

 private:
  robot::RobotInterface& robot_;
  FaultSchedule schedule_;
  std::uint64_t noise_seed_;
  SeededRandom random_;
  robot::RobotState held_;  // the last state returned while no stale event was active
  bool have_held_ = false;
  Eigen::VectorXd forwarded_tau_;
  bool have_forwarded_ = false;
  std::vector<bool> started_;
  long tick_ = 0;
  int events_started_ = 0;
  std::array<long, kNumFaultKinds> faulty_ticks_{};
};

}  // namespace ahqp::faults
