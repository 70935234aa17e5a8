// The one control loop over the robot interface: read (checked) -> tick -> write, with one status
// policy and a per-tick observer. ControlLoop::step() is one cycle and can be called from a
// robot's own 1 kHz callback (libfranka calls you, src/franka); ControlLoop::run() owns the clock
// for a simulated robot, whose write_torque() advances it.
#pragma once
#include <ahqp/controller/controller.hpp>
#include <ahqp/robot/robot_interface.hpp>

#include <string_view>

namespace ahqp::controller {

/// What one step found: the one status policy of every loop (the scenario runner, the soak, the
/// example, the libfranka callback). continues() tells which statuses end a loop.
enum class StepStatus {
  kOk = 0,
  kReadFailed,       ///< read_state() did not return kOk (the robot's fault or a size mismatch):
                     ///< no tick, nothing written
  kBadState,         ///< the measurement has a NaN/Inf entry: the controller ticked on it (its
                     ///< own policy latches the safe state, which commands a torque from its last
                     ///< usable reading) and that torque was written
  kControllerFault,  ///< the tick is in the safe state (TickStatus::is_fault): its safe torque
                     ///< was written
  kBadCommand,       ///< the tick produced a non-finite torque: not written
  kWriteFailed,      ///< write_torque() did not return kOk (a simulator's step failed)
};
std::string_view to_string(StepStatus status);
/// Whether a loop goes on after a step with this status: yes after kOk, kBadState and
/// kControllerFault (the controller keeps commanding its safe torque every tick, and a simulation
/// records the safe state to its end); no when the robot could not be read or commanded
/// (kReadFailed, kBadCommand, kWriteFailed). A real robot's callback may stop earlier, in its
/// documented way (src/franka stops at anything but kOk).
bool continues(StepStatus status);

/// One cycle as the observer sees it. Valid during on_step() only.
struct StepRecord {
  long index = 0;  ///< steps since reset()
  /// In on_step(): the step's status. In on_command(): kOk, or kBadState for a non-finite reading
  /// (the write has not happened yet).
  StepStatus status = StepStatus::kOk;
  const robot::RobotState* state = nullptr;  ///< the measurement used
  const ControllerData* data = nullptr;      ///< the tick's outputs (nullptr when no tick ran)
  double tick_us = 0.0;  ///< wall time of Controller::tick() (µs, steady clock); 0 without a tick
};

/// Called during each step. Must not allocate, throw, lock or print when the loop runs in a
/// robot's real-time callback.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  /// After the tick and before the write, with a finite command: the robot is still where it was
  /// measured. A simulated scene reads its figures (contacts, tool point) and sets the forces of
  /// the coming period here.
  virtual void on_command(const StepRecord& /*record*/) {}
  /// After the write (or after the step stopped), with the step's final status.
  virtual void on_step(const StepRecord& /*record*/) {}
};

class ControlLoop {
 public:
  /// Sizes the state for the robot. Throws std::invalid_argument when the robot's joint count
  /// differs from the controller's model.
  ControlLoop(Controller& controller, robot::RobotInterface& robot,
              StepObserver* observer = nullptr);

  /// Reads the robot once and re-anchors the controller there (Controller::reset). The next
  /// step() ticks on this same reading instead of reading again (one read per tick, so that a
  /// decorated robot's faults stay on their ticks). Returns kReadFailed or kBadState when that
  /// measurement is unusable (the controller is not reset).
  StepStatus reset();
  /// One cycle: read_state (checked: status; finiteness is classified, the controller handles a
  /// NaN itself) -> Controller::tick -> observer on_command -> write_torque (checked: finite) ->
  /// observer on_step. Never allocates, throws, locks or prints.
  StepStatus step();
  /// Owns the clock: `ticks` steps, stopping at the first that is not kOk; returns that status.
  StepStatus run(long ticks);

  const robot::RobotState& state() const { return state_; }
  long steps() const { return steps_; }

 private:
  StepStatus finish(StepStatus status, bool ticked, double tick_us);

  Controller& controller_;
  robot::RobotInterface& robot_;
  StepObserver* observer_;
  robot::RobotState state_;
  long steps_ = 0;
  bool fresh_ = false;  // state_ holds reset()'s reading, not yet ticked on
};

}  // namespace ahqp::controller
