// Synthetic runs with analytic motion, for the log and limit-checker tests.
#pragma once

#include <ahqp/analysis/run_log.hpp>
#include <ahqp/robot/joint_limits.hpp>

#include <cmath>

namespace ahqp::analysis::testing {

/// Panda-like limits (the numbers of the published table, re-typed here so that the checker is
/// tested against values it does not read from the project's files).
inline robot::JointLimits panda_like_limits() {
  robot::JointLimits l;
  l.q_min.resize(7);
  l.q_min << -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973;
  l.q_max.resize(7);
  l.q_max << 2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973;
  l.dq_max = Eigen::VectorXd::Constant(7, 2.175);
  l.dq_max.tail(3).setConstant(2.61);
  l.ddq_max.resize(7);
  l.ddq_max << 15, 7.5, 10, 12.5, 15, 20, 20;
  l.dddq_max = 500.0 * l.ddq_max;
  l.tau_max = Eigen::VectorXd::Constant(7, 87.0);
  l.tau_max.tail(3).setConstant(12.0);
  l.dtau_max = Eigen::VectorXd::Constant(7, 1000.0);
  l.tool_linear_velocity_max = 1.7;
  l.tool_angular_velocity_max = 2.5;
  return l;
}

/// Rest-to-rest motion q_d_i(t) = c_i + amplitude (1 − cos ω t) on every joint, q = q_d, τ a slow
/// sinusoid, sampled at dt for `ticks` ticks. Peak velocity amplitude·ω, acceleration amplitude·ω²,
/// jerk amplitude·ω³ (and amplitude·ω²/dt at the first tick, from rest).
inline RunLog cosine_run(double amplitude, double omega, int ticks, double dt = 1e-3) {
  const Eigen::VectorXd centre = (Eigen::VectorXd(7) << 0, -0.5, 0, -2, 0, 1.5, 0.5).finished();
  RunLog log;
  log.num_joints = 7;
  for (int k = 0; k < ticks; ++k) {
    const double t = k * dt;
    RunLogSample s;
    s.t = t;
    s.behaviour = "constrained";
    s.q_d = centre.array() + amplitude * (1.0 - std::cos(omega * t));
    s.dq_d = Eigen::VectorXd::Constant(7, amplitude * omega * std::sin(omega * t));
    s.q = s.q_d;
    s.dq = s.dq_d;
    s.tau = Eigen::VectorXd::Constant(7, 5.0 * std::sin(2.0 * t));
    s.x_a << 0.3, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0;
    s.x_d = s.x_a;
    s.xdot_d << 0.1 * std::sin(t), 0, 0, 0, 0, 0.2;
    s.solve_us = 4.0;
    s.status = "optimal";
    log.samples.push_back(s);
  }
  return log;
}

}  // namespace ahqp::analysis::testing
