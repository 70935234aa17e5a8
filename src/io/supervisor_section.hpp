// Private: the controller configuration reader's section readers for the other readers: the one
// reader of a `supervisor:` mapping (the configuration's `supervisor:` and a scenario's
// `controller.supervisor:`, the same keys, checks and wording) and of a scenario's compact
// `controller:` section.
#pragma once

#include <ahqp/controller/compliance_supervisor.hpp>
#include <ahqp/controller/gravity_estimator.hpp>
#include <ahqp/io/controller_section.hpp>

#include "../yaml/yaml_reader.hpp"

#include <functional>
#include <string>

namespace ahqp::io::detail {

/// Reads the keys `node` gives into `s` (the others keep their values); `field` names the mapping
/// in the errors ("supervisor", "controller.supervisor"). Throws yaml::Error.
void read_supervisor(const yaml::Reader& r, const YAML::Node& node, const std::string& field,
                     controller::SupervisorSettings& s);

/// Reads a `gravity_estimate:` mapping (the configuration's and a scenario's
/// `controller.gravity_estimate:`) into `s`; `field` names it in the errors. Throws yaml::Error.
void read_gravity_estimate(const yaml::Reader& r, const YAML::Node& node, const std::string& field,
                           controller::GravityEstimatorSettings& s);

/// A scenario's `controller:` mapping (its compact form, docs/scenarios.md) into `c`, its
/// supervisor through read_supervisor(). The caller checks what needs its robot:
/// `check_joints(list, field)` a per-joint list's length, `check_speeds(list, xdot_max)` the tool
/// speeds against the robot's limits. Throws yaml::Error.
void read_controller_section(
    const yaml::Reader& r, const YAML::Node& node, ControllerSection& c,
    const std::function<void(const YAML::Node&, const std::string&)>& check_joints,
    const std::function<void(const YAML::Node&, const tasks::Vector6d&)>& check_speeds);

}  // namespace ahqp::io::detail
