// The panda-reach script of DESIGN.md's `ahqp bench controller` contract, in a closed kinematic
// loop: reach to (0.7, 0, 0.4); at 0.6 s the target is removed (the free behaviour's swap) while
// a push displaces the measured q; at 0.9 s it is restored with target (0.42, 0.08, 0.24); the
// 2 s cycle repeats. Shared by the command line and the Google Benchmark.
#pragma once

#include <ahqp/controller/controller.hpp>
#include <ahqp/controller/default_stack.hpp>

#include <memory>

namespace ahqp::controller {

class ReachScript {
 public:
  static constexpr double kCycleSeconds = 2.0;

  /// Builds the default stack in `layout` on `model` and the controller (allocates).
  ReachScript(const robot::RobotModel& model, tasks::Layout layout);

  /// Runs one tick of the script (edits, push, classical reference) and of the controller.
  /// Never allocates.
  TickStatus step();

  Controller& controller() { return *controller_; }
  long tick_index() const { return tick_; }

 private:
  const robot::RobotModel& model_;
  std::unique_ptr<Controller> controller_;
  DefaultStackIds ids_;
  tasks::TargetTask* target_ = nullptr;  // the stack's target task (augmented layout)
  Eigen::Isometry3d X_first_, X_second_;
  Eigen::Isometry3d X_reference_;  // classical layout: the externally planned x_d
  Eigen::VectorXd q_, dq_, q_measured_, push_;
  long tick_ = 0;
};

}  // namespace ahqp::controller
