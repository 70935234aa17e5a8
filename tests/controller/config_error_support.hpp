// Shared by the controller-configuration tests: the message a YAML text is refused with.
#pragma once

#include "panda_fixture.hpp"

#include <ahqp/io/controller_config.hpp>

#include <string>

namespace ahqp::io::testing {

/// The ConfigError message parse_controller_config gives `yaml` (read as "stack.yaml" for the
/// shipped Panda), or "" when it is accepted.
inline std::string error_of(const std::string& yaml) {
  try {
    parse_controller_config(yaml, "stack.yaml", controller::testing::panda());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace ahqp::io::testing
