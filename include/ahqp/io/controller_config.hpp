// The controller's configuration from YAML: layout, gains, supervisor, tasks and levels. The schema
// is documented in docs/configuration.md; its defaults are the default stack of DESIGN.md.
#pragma once

#include <ahqp/controller/controller.hpp>
#include <ahqp/controller/stack.hpp>
#include <ahqp/io/controller_section.hpp>
#include <ahqp/robot/robot_model.hpp>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

namespace ahqp::io {

/// A configuration that cannot be used: the message names the file, the line and column, the
/// field and what was expected ("stack.yaml:12:5: tasks[2].gain: expected a number >= 0").
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The ceilings a configuration may not exceed (docs/configuration.md, "Bounds"): a file can make
/// the robot softer, slower or more careful than its limits, never stiffer or faster.
namespace bounds {
/// Joint stiffness K_qp per joint (N·m/rad): a quarter of the range of the Panda's own internal
/// joint impedance, K_θ ∈ [0, 14250] (libfranka 0.9.2, Robot::setJointImpedance), and 5× the
/// shipped 600.
inline constexpr double kJointStiffnessMax = 3000.0;
/// Joint damping K_qd per joint (N·m·s/rad): 2× the shipped 50.
inline constexpr double kJointDampingMax = 100.0;
/// Cartesian stiffness: translational and rotational ranges of the Panda's internal Cartesian
/// impedance (libfranka 0.9.2, Robot::setCartesianImpedance): [10, 3000] N/m, [1, 300] N·m/rad.
inline constexpr double kCartesianStiffnessMin[2] = {10.0, 1.0};
inline constexpr double kCartesianStiffnessMax[2] = {3000.0, 300.0};
/// First-order gains (CLIK K_p, target K_t, posture and yield gains, 1/s) times the control
/// period: the discrete loop e ← (1 − K Δt) e overshoots for K Δt > 1 and diverges beyond 2.
inline constexpr double kGainTimesDtMax = 1.0;
/// Limit scales and braking fractions lie in (0, 1]: 1 is the robot's limit.
inline constexpr double kScaleMax = 1.0;
}  // namespace bounds

struct ControllerConfig {
  controller::ControllerSettings settings;
  std::unique_ptr<controller::Stack> stack;
};

/// Reads `file` for `model` (whose home configuration and tool pose are the defaults of the
/// posture and target tasks). Throws ConfigError. Allocates (setup).
ControllerConfig load_controller_config(const std::filesystem::path& file,
                                        const robot::RobotModel& model);

/// The default stack with a compact section's values and gains (a scenario's `controller:`,
/// read by this reader too: src/io/supervisor_section.hpp). Gains the section does not give stay
/// empty (the controller takes the robot folder's). Allocates (setup).
ControllerConfig controller_from_section(const ControllerSection& section,
                                         const robot::RobotModel& model);

/// The same from YAML text; `source` names it in the errors.
ControllerConfig parse_controller_config(const std::string& yaml, const std::string& source,
                                         const robot::RobotModel& model);

}  // namespace ahqp::io
