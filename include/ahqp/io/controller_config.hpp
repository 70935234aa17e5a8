// The controller's configuration from YAML: layout, gains, supervisor, tasks and levels. The schema
// is documented in docs/configuration.md; its defaults are the default stack of DESIGN.md.
#pragma once

#include <ahqp/controller/controller.hpp>
#include <ahqp/controller/stack.hpp>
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

struct ControllerConfig {
  controller::ControllerSettings settings;
  std::unique_ptr<controller::Stack> stack;
};

/// Reads `file` for `model` (whose home configuration and tool pose are the defaults of the
/// posture and target tasks). Throws ConfigError. Allocates (setup).
ControllerConfig load_controller_config(const std::filesystem::path& file,
                                        const robot::RobotModel& model);

/// The same from YAML text; `source` names it in the errors.
ControllerConfig parse_controller_config(const std::string& yaml, const std::string& source,
                                         const robot::RobotModel& model);

}  // namespace ahqp::io
