// The per-tick log of a run (log.csv of DESIGN.md's contract): writing, reading, column names.
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ahqp::analysis {

/// Thrown by read_run_log() for an unreadable or malformed file: names the file, line and column.
class RunLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One control tick as logged. Poses are position (m, W) + unit quaternion (w, x, y, z).
struct RunLogSample {
  double t = 0.0;             ///< s since the start of the run
  std::string behaviour;      ///< "constrained" or "free"
  Eigen::VectorXd q, dq;      ///< measured joint positions (rad) and velocities (rad/s)
  Eigen::VectorXd q_d, dq_d;  ///< the controller's joint references
  Eigen::VectorXd tau;        ///< commanded torque after saturation (N·m)
  Eigen::Matrix<double, 7, 1> x_a =
      Eigen::Matrix<double, 7, 1>::Zero();  ///< x, y, z, qw, qx, qy, qz
  Eigen::Matrix<double, 7, 1> x_d = Eigen::Matrix<double, 7, 1>::Zero();
  Eigen::Matrix<double, 6, 1> xdot_d = Eigen::Matrix<double, 6, 1>::Zero();  ///< linear, angular
  Eigen::Vector3d f_h = Eigen::Vector3d::Zero();  ///< force the person exerts on the robot (N, W)
  double solve_us = 0.0;
  /// The tick status (to_string of the controller's status). Engagements of the output guards are
  /// appended as `+tau_saturated` and `+rate_limited`, e.g. "optimal+rate_limited".
  std::string status;
};

/// The columns of log.csv for n joints, in order: t, behaviour, q_1..q_n, dq_1..dq_n,
/// q_d_1..q_d_n, dq_d_1..dq_d_n, tau_1..tau_n, x_a_x, x_a_y, x_a_z, x_a_qw, x_a_qx, x_a_qy,
/// x_a_qz, the same for x_d_, xdot_d_1..xdot_d_6, f_h_x, f_h_y, f_h_z, solve_us, status.
std::vector<std::string> run_log_columns(int num_joints);

/// A whole run held in memory, one sample per tick.
struct RunLog {
  int num_joints = 0;
  std::vector<RunLogSample> samples;
};

/// Writes `log` as CSV (header row, then one row per tick; numbers with 15 significant digits).
/// Throws RunLogError when the file cannot be written.
void write_run_log(const RunLog& log, const std::filesystem::path& file);

/// Reads a log.csv. Columns are found by name (order free, extra columns ignored); the joint
/// count is taken from the q_i columns. Throws RunLogError naming file, line and column.
RunLog read_run_log(const std::filesystem::path& file);

}  // namespace ahqp::analysis
