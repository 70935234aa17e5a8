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
  /// Outputs that are missing, empty or incomplete (a full disk, a 0-byte or truncated PNG, a
  /// plotter or renderer that failed): the run's outputs are not whole. Empty when all are.
  std::vector<std::string> errors;
};

/// The record `ahqp run` leaves in its output folder: the files it wrote, one relative path a line.
inline constexpr const char* kOutputManifest = ".ahqp-outputs";

/// Makes `out_dir` ready for a run: creates it, or removes the files an earlier run listed in
/// its manifest (stale plots or snapshots would otherwise sit beside the new ones). A folder with
/// any other entry is refused (std::runtime_error naming it): ahqp never deletes what it did not
/// write.
void prepare_output_folder(const std::filesystem::path& out_dir);

/// Lists every file under `out_dir` in its manifest (call after the last output is written).
void record_output_folder(const std::filesystem::path& out_dir);

/// Empty when `file` is a whole output: it exists and is not empty; a .png has the PNG signature
/// and ends with its IEND chunk; .csv and .json end with a newline. Otherwise what is wrong.
std::string check_output_file(const std::filesystem::path& file);

/// Writes out_dir/log.csv (unless the run streamed it there already: RunResult::log_file),
/// metrics.json, the plots (with the baseline's curves dashed), one PNG
/// per snapshot (snapshot_<name>.png) and, with a baseline, baseline/log.csv. Creates out_dir.
/// Throws std::runtime_error when out_dir cannot be created; every output that cannot be written
/// or comes out incomplete (log.csv and metrics.json too, e.g. on a full disk) is listed in
/// `errors`. Each written file is checked with
/// check_output_file(); the manifest is written last.
WrittenOutputs write_outputs(const Scenario& scenario, const RunResult& run,
                             const RunResult* baseline, const std::filesystem::path& out_dir,
                             const OutputSettings& settings = {});

/// The same, for a caller done with the runs' kept rows: once metrics.json and the plots are
/// written, the rows `run` and `baseline` kept for them (RunResult::log's samples, tool_position,
/// tau_dev; up to RunOptions::max_kept_rows each, about 26 MB) are released and the freed heap is
/// handed back to the system before the snapshot renderer starts, so that a long run's peak memory
/// is the renderer's or the run's, not their sum (`ahqp run`, docs/scenarios.md). The written files
/// are the same as write_outputs()'s.
WrittenOutputs write_outputs_releasing_rows(const Scenario& scenario, RunResult& run,
                                            RunResult* baseline,
                                            const std::filesystem::path& out_dir,
                                            const OutputSettings& settings = {});

}  // namespace ahqp::scenario
