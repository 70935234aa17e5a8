// Private: the one reader of a `supervisor:` mapping (compliance supervisor settings), for the
// controller configuration (`supervisor:`) and a scenario's `controller.supervisor:`, so that both
// take the same keys with the same checks and wording.
#pragma once

#include <ahqp/controller/compliance_supervisor.hpp>

#include "../yaml/yaml_reader.hpp"

#include <string>

namespace ahqp::io::detail {

/// Reads the keys `node` gives into `s` (the others keep their values); `field` names the mapping
/// in the errors ("supervisor", "controller.supervisor"). Throws yaml::Error.
void read_supervisor(const yaml::Reader& r, const YAML::Node& node, const std::string& field,
                     controller::SupervisorSettings& s);

}  // namespace ahqp::io::detail
