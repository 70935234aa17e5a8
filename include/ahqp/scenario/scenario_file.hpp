// Loading a scenario from its YAML file (schema: docs/scenarios.md).
#pragma once

#include <ahqp/scenario/scenario.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace ahqp::scenario {

/// A scenario file that cannot be used. The message is one line: "FILE:LINE:COLUMN: what is wrong,
/// what was expected" (LINE and COLUMN 1-based; only FILE when the file cannot be read).
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and checks a scenario file. Relative paths in it are relative to the file's folder.
/// Unknown keys, wrong types, out-of-range values and missing required keys are errors. Checks
/// the referenced model and scene files exist (it does not load them). Throws ScenarioError.
Scenario load_scenario(const std::filesystem::path& file);

}  // namespace ahqp::scenario
