// Writes what `ahqp run` leaves in its output folder: log.csv, metrics.json, the plots and the
// rendered snapshots.
#pragma once

#include <ahqp/scenario/scenario.hpp>
#include <ahqp/scenario/scenario_runner.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace ahqp::scenario {

struct OutputSettings {
  bool plots = true;      ///< gnuplot figures (when the scenario asks for them)
  bool snapshots = true;  ///< EGL renderings of SceneState entries
};

struct WrittenOutputs {
  nlohmann::ordered_json metrics;
  std::vector<std::filesystem::path> files;
  std::vector<std::string> warnings;  ///< e.g. a renderer that could not start
};

/// Writes out_dir/log.csv, metrics.json, the plots (with the baseline's curves dashed), one PNG
/// per snapshot (snapshot_<name>.png) and, with a baseline, baseline/log.csv. Creates out_dir.
/// Throws std::runtime_error when a file cannot be written; a failing plotter or renderer is
/// reported in `warnings` instead.
WrittenOutputs write_outputs(const Scenario& scenario, const RunResult& run,
                             const RunResult* baseline, const std::filesystem::path& out_dir,
                             const OutputSettings& settings = {});

}  // namespace ahqp::scenario
