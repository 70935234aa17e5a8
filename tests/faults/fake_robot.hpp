// A deterministic robot for the fault tests: its state is a known function of the tick, and it
// records every torque it receives.
#pragma once

#include <ahqp/robot/robot_interface.hpp>

#include <Eigen/Core>

#include <cmath>
#include <string>
#include <vector>

namespace ahqp::faults::test {

class FakeRobot final : public robot::RobotInterface {
 public:
  explicit FakeRobot(int n = 7) : names_(static_cast<std::size_t>(n), "j"), last_tau_(n) {
    last_tau_.setZero();
  }

  /// The true state at tick k: q_i = sin(0.01 k + i), q̇_i = cos(0.01 k + i), t = k Δt.
  static double q_at(long k, int i) { return std::sin(0.01 * static_cast<double>(k) + i); }
  static double dq_at(long k, int i) { return std::cos(0.01 * static_cast<double>(k) + i); }

  int num_joints() const override { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& joint_names() const override { return names_; }
  double period() const override { return 1e-3; }

  robot::RobotInterfaceStatus read_state(robot::RobotState& state) override {
    if (state.q.size() != num_joints() || state.dq.size() != num_joints()) {
      return robot::RobotInterfaceStatus::kSizeMismatch;
    }
    state.t = static_cast<double>(tick_) * period();
    for (int i = 0; i < num_joints(); ++i) {
      state.q[i] = q_at(tick_, i);
      state.dq[i] = dq_at(tick_, i);
    }
    return robot::RobotInterfaceStatus::kOk;
  }

  robot::RobotInterfaceStatus write_torque(double /*t*/,
                                           const Eigen::Ref<const Eigen::VectorXd>& tau) override {
    ++tick_;
    if (tau.size() != num_joints() || !tau.allFinite()) {
      return robot::RobotInterfaceStatus::kRejectedCommand;
    }
    last_tau_ = tau;
    return robot::RobotInterfaceStatus::kOk;
  }

  long tick() const { return tick_; }
  const Eigen::VectorXd& last_tau() const { return last_tau_; }

 private:
  std::vector<std::string> names_;
  Eigen::VectorXd last_tau_;
  long tick_ = 0;
};

}  // namespace ahqp::faults::test
