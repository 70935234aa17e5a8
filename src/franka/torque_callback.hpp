// The 1 kHz torque callback of the libfranka backend, as an object: what
// franka::Robot::control(callback) calls each millisecond. It steps the scenario's controller
// through controller::ControlLoop and turns its torque into the command libfranka sends
// (docs/franka.md): τ − g(q) of our model, low-pass (optional) and limitRate against tau_J_d,
// finite by construction. A private header of the layer (it carries libfranka types): the tests
// and the benchmark include it to drive the callback without a robot.
#pragma once
#include <ahqp/controller/controller.hpp>
#include <ahqp/franka/franka_backend.hpp>
#include <ahqp/robot/payload.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/scenario/scenario.hpp>
#include <ahqp/scenario/scenario_runner.hpp>

#include <franka/control_types.h>
#include <franka/duration.h>
#include <franka/robot_state.h>

#include <memory>
#include <string>

namespace ahqp::tasks {
class TargetTask;
}

namespace ahqp::franka {

class TorqueCallback {
 public:
  /// `controller` must stay alive and be reset by the first call (the callback does it from the
  /// first state); `result` receives the switches at once and the log and its figures at
  /// finish() (bounded memory: FrankaRunOptions::log_file, max_kept_rows, log_buffer_rows).
  /// `target` (may be null) gets the scenario's target events. Setup: allocates.
  TorqueCallback(const scenario::Scenario& scenario, const robot::RobotModel& model,
                 controller::Controller& controller, tasks::TargetTask* target,
                 const FrankaRunOptions& options, scenario::RunResult& result);
  ~TorqueCallback();
  TorqueCallback(const TorqueCallback&) = delete;
  TorqueCallback& operator=(const TorqueCallback&) = delete;

  /// One cycle. Never allocates, throws, locks or prints; the torque is always finite. Returns
  /// franka::MotionFinished at the scenario's end and at the end of a stop.
  ::franka::Torques operator()(const ::franka::RobotState& state, ::franka::Duration period);

  /// A grasp of the scenario that changes the payload (`payload: true`) is due: the call at its
  /// tick does not step the controller, it ends the motion (MotionFinished with the last desired
  /// torque), since libfranka's setLoad is refused during a motion. The caller then tells the
  /// robot (setLoad) and this callback (load_told()) and starts control() again with the same
  /// callback: its clock follows the robot's (RobotState::time), so the scenario and the
  /// controller go on where they were. Returns the grasp's index in scenario.grasps, or -1.
  int pending_grasp() const;
  /// The robot now adds the gravity of `load` (setLoad was accepted): our g(q) subtracted from
  /// the command uses it at once, and the controller's model moves to it over
  /// 0.2 s, the in-process runner's ramp at a grasp (scenario_runner.cpp). Clears pending_grasp()
  /// and moves on to the next grasp. Before the first call (a grasp at t = 0), the controller's
  /// ramp starts after its reset. Setup time: not real-time.
  void load_told(const robot::Payload& load);

  /// The end of the log (setup time, after the last call): waits for the writer thread to take
  /// every row, closes options.log_file, and fills `result`: the kept rows (every log_stride-th),
  /// the limit and recovery reports over every tick, ticks_run, log_error. Idempotent; the
  /// destructor calls it.
  void finish();

  /// Set once the callback has entered its stop (the reason and the time), else empty.
  std::string failure() const;
  bool stopping() const;
  /// Ticks logged so far.
  long logged() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ahqp::franka
