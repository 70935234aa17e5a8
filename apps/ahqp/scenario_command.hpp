// What `ahqp run` and `ahqp demo` share: run a scenario (and its baseline), write the outputs,
// print a short summary, a progress bar on a terminal only.
#pragma once

#include <ahqp/render/video_writer.hpp>
#include <ahqp/scenario/scenario_file.hpp>
#include <ahqp/scenario/scenario_outputs.hpp>
#include <ahqp/scenario/scenario_runner.hpp>
#include <ahqp/viewer/run_video.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

namespace ahqp::cli {

/// The exit status of `ahqp run` and `ahqp demo` (docs/scenarios.md, "Exit status"). When
/// several apply, the first in this order wins: 1, 3, 2, 6, 4, 5.
enum RunExit : int {
  kRunOk = 0,             ///< completed, every output written, no limit engaged or violated
  kRunBadInput = 1,       ///< bad scenario, model or option; output folder refused
  kRunStopped = 2,        ///< the run stopped early (plant fault)
  kRunOutputFailed = 3,   ///< an output is missing, empty or incomplete (e.g. a full disk)
  kRunLimitViolated = 4,  ///< a commanded limit was exceeded (DESIGN.md's limits rule)
  kRunSaturated = 5,      ///< the torque was saturated or rate-limited on some tick
  kRunSafeState = 6,      ///< the controller entered a safe state
};

inline const char* run_exit_help() {
  return "Exit status: 0 the run completed, wrote every output and held every limit; 1 bad input "
         "(scenario, model, options) or an output folder holding files an earlier run did not "
         "write; 2 the run stopped early (plant fault); 3 an output is missing, empty or "
         "incomplete (full disk, 0-byte or truncated PNG); 4 a commanded limit was exceeded; 5 the "
         "torque was saturated or rate-limited; 6 the controller entered a safe state. With "
         "several, the first of 1, 3, 2, 6, 4, 5 is returned; each is printed on stderr.";
}

/// Runs `file` into `out_dir`; returns the process exit status (0: the run completed). Errors are
/// printed as one line prefixed by `command`.
inline int run_scenario_command(const std::string& command, const std::filesystem::path& file,
                                const std::filesystem::path& out_dir, bool baseline,
                                std::optional<std::uint64_t> seed, bool log_solve_time = false,
                                bool video = false) {
  try {
    if (video && render::find_ffmpeg().empty()) {
      throw std::runtime_error(
          "--video needs ffmpeg, which is not installed (no ffmpeg on PATH; install Debian's "
          "package: apt-get install ffmpeg)");
    }
    const scenario::Scenario s = scenario::load_scenario(file);
    for (const std::string& warning : s.warnings) {
      std::fprintf(stderr, "%s: warning: %s\n", command.c_str(), warning.c_str());
    }
    // Stale outputs of an earlier run go first; a folder of other files is refused.
    scenario::prepare_output_folder(out_dir);
    const bool tty = isatty(STDERR_FILENO) != 0;
    const auto progress_bar = [tty](const std::string& label) {
      std::function<void(double)> bar;
      if (tty) {
        bar = [label](double fraction) {
          const int width = 40, filled = static_cast<int>(fraction * width + 0.5);
          std::fprintf(stderr, "\r%-9s [%s%s] %3d%%", label.c_str(),
                       std::string(static_cast<std::size_t>(filled), '#').c_str(),
                       std::string(static_cast<std::size_t>(width - filled), ' ').c_str(),
                       static_cast<int>(fraction * 100.0 + 0.5));
          if (fraction >= 1.0) std::fprintf(stderr, "\n");
        };
      }
      return bar;
    };
    scenario::RunOptions options;
    options.seed = seed;
    options.log_solve_time = log_solve_time;
    options.progress = progress_bar(s.name);
    options.log_file = out_dir / "log.csv";  // streamed: bounded memory for any duration
    std::string video_error;
    std::optional<viewer::RunVideoRecorder> recorder;
    if (video) recorder.emplace(s).attach(options);
    scenario::RunResult run = scenario::run_scenario(s, options);
    options.on_tick = nullptr;
    std::optional<scenario::RunResult> base;
    if (baseline) {
      options.baseline = true;
      options.progress = progress_bar("baseline");
      std::filesystem::create_directories(out_dir / "baseline");
      options.log_file = out_dir / "baseline" / "log.csv";
      base = scenario::run_scenario(s, options);
    }
    for (const std::string& note : run.notes) {
      std::fprintf(stderr, "%s: note: %s\n", command.c_str(), note.c_str());
    }
    const scenario::WrittenOutputs out =
        scenario::write_outputs_releasing_rows(s, run, base ? &*base : nullptr, out_dir);
    for (const std::string& warning : out.warnings) {
      std::fprintf(stderr, "%s: warning: %s\n", command.c_str(), warning.c_str());
    }
    const auto& m = out.metrics;
    std::printf("%s: %s, %.2f s simulated in %.2f s (realtime factor %.1f), %zu switch(es)\n",
                command.c_str(), s.name.c_str(), m["duration_s"].get<double>(),
                m["wall_time_s"].get<double>(), m["realtime_factor"].get<double>(),
                m["switches"].size());
    std::printf(
        "limits: %d violation(s), max excess %g, tau saturated %d tick(s), rate limited %d "
        "tick(s); max solve %.0f us\n",
        m["limit_violations"].get<int>(), m["max_limit_violation"].get<double>(),
        m["tau_saturated_ticks"].get<int>(), m["rate_limited_ticks"].get<int>(),
        m["max_solve_us"].get<double>());
    std::printf(
        "wrote %zu file(s) to %s (metrics.json, log.csv, plots, snapshots)\n",
        static_cast<std::size_t>(std::count_if(
            out.files.begin(), out.files.end(),
            [](const std::filesystem::path& f) { return scenario::check_output_file(f).empty(); })),
        out_dir.string().c_str());
    if (recorder) {
      try {
        recorder->write(out_dir / "run.mp4");
        scenario::record_output_folder(out_dir);  // the manifest lists run.mp4 too
        std::printf("wrote %s (%d frames at 30 fps)\n", (out_dir / "run.mp4").string().c_str(),
                    recorder->num_frames());
      } catch (const std::exception& e) {
        video_error = std::string("run.mp4: ") + e.what();
      }
    }
    // Every problem is printed; the exit status is the first that applies in RunExit's order.
    int status = kRunOk;
    const auto problem = [&](int code, const std::string& text) {
      std::fprintf(stderr, "%s: %s\n", command.c_str(), text.c_str());
      if (status == kRunOk) status = code;
    };
    for (const std::string& error : out.errors) problem(kRunOutputFailed, "output: " + error);
    if (!video_error.empty()) problem(kRunOutputFailed, "output: " + video_error);
    if (!run.failure.empty()) problem(kRunStopped, run.failure);
    if (run.safe_state_ticks > 0) {
      problem(kRunSafeState, "the controller entered a safe state (" + run.first_safe_state_status +
                                 ") at t = " + std::to_string(run.first_safe_state_t) + " s, for " +
                                 std::to_string(run.safe_state_ticks) + " tick(s)");
    }
    if (m["limit_violations"].get<int>() > 0) {
      problem(kRunLimitViolated, std::to_string(m["limit_violations"].get<int>()) +
                                     " commanded limit violation(s) (metrics.json "
                                     "first_limit_violations)");
    }
    const int saturated = m["tau_saturated_ticks"].get<int>();
    const int rate_limited = m["rate_limited_ticks"].get<int>();
    if (saturated > 0 || rate_limited > 0) {
      problem(kRunSaturated, "the torque was saturated on " + std::to_string(saturated) +
                                 " tick(s) and rate-limited on " + std::to_string(rate_limited) +
                                 " tick(s)");
    }
    return status;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
    return kRunBadInput;
  }
}

}  // namespace ahqp::cli
