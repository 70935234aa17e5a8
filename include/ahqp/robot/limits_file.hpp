// The limits file beside a robot model (YAML): the controlled joints and their non-position limits.
#pragma once

#include <ahqp/robot/joint_limits.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace ahqp::robot {

/// Contents of a limits file, e.g. models/panda/limits.yaml:
///   joints: [joint1, ...]            optional; default: every hinge/slide joint of the model in
///   order dq_max, ddq_max, dddq_max, tau_max, dtau_max: [n non-negative numbers each], required
///   tool: {linear_velocity_max, angular_velocity_max}   optional, m/s and rad/s
///   tool_frame, flange_frame: frame names               optional; default "tcp" and "flange"
/// `limits.q_min` / `q_max` stay empty: positions come from the model file.
struct LimitsFile {
  std::filesystem::path file;
  std::vector<std::string> joints;  ///< empty when the file does not list them
  JointLimits limits;
  std::string tool_frame = "tcp";
  std::string flange_frame = "flange";
};

/// Reads and checks a limits file. Throws ModelError naming the file, the key and (when known)
/// the line: missing file, bad YAML, a missing, non-numeric, negative or non-finite entry, lists
/// of different lengths. Setup-time only.
LimitsFile read_limits_file(const std::filesystem::path& file);

}  // namespace ahqp::robot
