// Test helpers: buffers a task writes into, and random states.
#pragma once

#include <ahqp/robot/joint_limits.hpp>
#include <ahqp/tasks/task.hpp>

#include <Eigen/Geometry>

#include <random>

namespace ahqp::tasks::testing {

/// Owns the blocks of one task's rows, filled with garbage so that a task that forgets to write an
/// entry fails its test.
struct RowBuffers {
  RowBuffers(const Task& task, const VariableLayout& layout) {
    const RowCounts counts = task.row_counts(layout);
    const int nv = layout.num_variables();
    A = Eigen::MatrixXd::Constant(counts.equalities, nv, 1e6);
    b = Eigen::VectorXd::Constant(counts.equalities, 1e6);
    C = Eigen::MatrixXd::Constant(counts.inequalities, nv, 1e6);
    lower = Eigen::VectorXd::Constant(counts.inequalities, 1e6);
    upper = Eigen::VectorXd::Constant(counts.inequalities, 1e6);
    index = Eigen::VectorXi::Constant(counts.bounds, -7);
    coefficient = Eigen::VectorXd::Constant(counts.bounds, 1e6);
    bound_lower = Eigen::VectorXd::Constant(counts.bounds, 1e6);
    bound_upper = Eigen::VectorXd::Constant(counts.bounds, 1e6);
  }
  void write(const Task& task, const TickContext& context) {
    TaskRows rows{A, b, C, lower, upper, index, coefficient, bound_lower, bound_upper};
    task.write(context, rows);
  }
  Eigen::MatrixXd A, C;
  Eigen::VectorXd b, lower, upper, coefficient, bound_lower, bound_upper;
  Eigen::VectorXi index;
};

inline Eigen::Isometry3d random_pose(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng))
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * 0.5;
  return X;
}

inline Eigen::VectorXd random_vector(std::mt19937& rng, int size, double scale = 1.0) {
  std::normal_distribution<double> normal;
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v(i) = scale * normal(rng);
  return v;
}

/// The Panda's published limits (reference/panda-parameters.md, table 2).
inline robot::JointLimits panda_limits() {
  robot::JointLimits limits;
  limits.q_min.resize(7);
  limits.q_min << -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973;
  limits.q_max.resize(7);
  limits.q_max << 2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973;
  limits.dq_max.resize(7);
  limits.dq_max << 2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61;
  limits.ddq_max.resize(7);
  limits.ddq_max << 15, 7.5, 10, 12.5, 15, 20, 20;
  limits.dddq_max.resize(7);
  limits.dddq_max << 7500, 3750, 5000, 6250, 7500, 10000, 10000;
  limits.tau_max.resize(7);
  limits.tau_max << 87, 87, 87, 87, 12, 12, 12;
  limits.dtau_max = Eigen::VectorXd::Constant(7, 1000.0);
  limits.tool_linear_velocity_max = 1.7;  // table 3
  limits.tool_angular_velocity_max = 2.5;
  return limits;
}

/// A random context of a 7-joint arm: random J, H (SPD), references and measured state.
inline TickContext random_context(std::mt19937& rng, const VariableLayout& layout,
                                  const robot::JointLimits& limits) {
  TickContext context(layout);
  const int n = layout.n;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  context.dt = 1e-3 * (0.5 + unit(rng));
  for (int i = 0; i < n; ++i) {
    context.q(i) = limits.q_min(i) + unit(rng) * (limits.q_max(i) - limits.q_min(i));
    context.q_d_prev(i) = limits.q_min(i) + unit(rng) * (limits.q_max(i) - limits.q_min(i));
  }
  context.dq = random_vector(rng, n, 0.5);
  context.dq_d_prev = random_vector(rng, n, 0.5);
  context.ddq_d_prev = random_vector(rng, n, 2.0);
  context.X_Wa = random_pose(rng);
  context.X_Wd_prev = random_pose(rng);
  context.J = Eigen::MatrixXd(random_vector(rng, 6 * n)).reshaped(6, n);
  const Eigen::MatrixXd L = Eigen::MatrixXd(random_vector(rng, n * n)).reshaped(n, n);
  context.H = L * L.transpose() + Eigen::MatrixXd::Identity(n, n);
  context.m = random_vector(rng, n, 5.0);
  context.g = random_vector(rng, n, 5.0);
  context.xdot_d_prev = random_vector(rng, 6, 0.2);
  context.xddot_d_prev = random_vector(rng, 6, 1.0);
  context.xdot_d_ref = random_vector(rng, 6, 0.2);
  context.chi_prev = random_vector(rng, layout.num_variables(), 0.3);
  context.limits = &limits;
  return context;
}

}  // namespace ahqp::tasks::testing
