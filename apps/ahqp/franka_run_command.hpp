// `ahqp run FILE --robot franka:HOST --out DIR`: the scenario's controller through libfranka
// against the Panda (or `ahqp franka-sim`) at HOST (docs/franka.md). Exit status: 0 the run
// completed, 1 a setup error (the file, the connection, a refused setting, an output folder of
// other files), 2 the run was stopped (the controller's fault, the robot's reflex, a lost
// connection; the reason on stderr), 3 an output is missing or incomplete (log.csv is streamed
// to DIR as the run goes, so a full disk or a writer that fell behind is reported here).
#pragma once
#ifdef AHQP_HAVE_FRANKA
#include <ahqp/franka/franka_backend.hpp>
#endif
#include <ahqp/scenario/scenario_file.hpp>
#include <ahqp/scenario/scenario_outputs.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

namespace ahqp::cli {

struct RobotRunOptions {
  std::string robot;  ///< "franka:HOST"
  bool enforce_realtime = false;
  bool error_recovery = false;
  std::string cutoff_frequency;  ///< "--cutoff-frequency HZ" as given; empty: libfranka's default
};

/// The value of --cutoff-frequency: a number in (0, 1000] Hz, else a message naming the option.
inline std::optional<double> parse_cutoff_frequency(const std::string& text, std::string& error) {
  double value = 0.0;
  std::size_t used = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value) || !(value > 0.0) ||
      value > 1000.0) {
    error = "--cutoff-frequency '" + text +
            "': expected a frequency in (0, 1000] Hz (1000 switches the filter off; default 100)";
    return std::nullopt;
  }
  return value;
}

inline int run_on_robot_command(const std::string& command, const std::filesystem::path& file,
                                const std::filesystem::path& out_dir, const RobotRunOptions& o) {
  const std::string prefix = "franka:";
  if (o.robot.rfind(prefix, 0) != 0 || o.robot.size() == prefix.size()) {
    std::fprintf(stderr, "%s: --robot '%s': expected franka:HOST (e.g. franka:172.16.0.2)\n",
                 command.c_str(), o.robot.c_str());
    return 1;
  }
#ifndef AHQP_HAVE_FRANKA
  (void)file;
  (void)out_dir;
  std::fprintf(stderr,
               "%s: --robot: this build has no franka layer (libfranka >= 0.9.2 was not found "
               "or built; docs/franka.md)\n",
               command.c_str());
  return 1;
#else
  try {
    const scenario::Scenario s = scenario::load_scenario(file);
    // Stale outputs of an earlier run go first; a folder of other files is refused.
    scenario::prepare_output_folder(out_dir);
    franka::FrankaRunOptions options;
    options.host = o.robot.substr(prefix.size());
    options.log_file = out_dir / "log.csv";  // streamed: bounded memory for any duration
    options.enforce_realtime = o.enforce_realtime;
    options.automatic_error_recovery = o.error_recovery;
    if (!o.cutoff_frequency.empty()) {
      std::string error;
      const std::optional<double> cutoff = parse_cutoff_frequency(o.cutoff_frequency, error);
      if (!cutoff) {
        std::fprintf(stderr, "%s: %s\n", command.c_str(), error.c_str());
        return 1;
      }
      options.cutoff_frequency = *cutoff;
    }
    scenario::RunResult run = franka::run_scenario_on_franka(s, options);
    scenario::OutputSettings settings;
    settings.snapshots = false;  // no plant state over libfranka
    // As `ahqp run` in process: the kept rows are freed once metrics.json and the plots are
    // written (a long run's peak memory is the run's or the writer's, not their sum).
    const scenario::WrittenOutputs out =
        scenario::write_outputs_releasing_rows(s, run, nullptr, out_dir, settings);
    for (const std::string& warning : out.warnings) {
      std::fprintf(stderr, "%s: warning: %s\n", command.c_str(), warning.c_str());
    }
    const auto& m = out.metrics;
    char filter[32] = "off";
    if (options.cutoff_frequency < 1000.0) {
      std::snprintf(filter, sizeof(filter), "%g Hz", options.cutoff_frequency);
    }
    std::printf(
        "%s: %s on %s, %.2f s in %.2f s, %zu switch(es); max solve %.0f us; torque filter %s\n",
        command.c_str(), s.name.c_str(), o.robot.c_str(), m["duration_s"].get<double>(),
        m["wall_time_s"].get<double>(), m["switches"].size(), m["max_solve_us"].get<double>(),
        filter);
    std::printf("wrote %zu file(s) to %s\n", out.files.size(), out_dir.string().c_str());
    for (const std::string& error : out.errors) {
      std::fprintf(stderr, "%s: output: %s\n", command.c_str(), error.c_str());
    }
    if (!run.failure.empty()) {
      std::fprintf(stderr, "%s: %s\n", command.c_str(), run.failure.c_str());
      return 2;
    }
    return out.errors.empty() ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
    return 1;
  }
#endif
}

}  // namespace ahqp::cli
