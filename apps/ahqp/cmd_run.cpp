// `ahqp run SCENARIO.yaml --out DIR [--baseline] [--seed S] [--timing]`: runs a simulated scenario
// and writes log.csv, metrics.json, the plots and the snapshots into DIR (DESIGN.md's contract).
#include "command_registry.hpp"
#include "franka_run_command.hpp"
#include "scenario_command.hpp"

#include <memory>

namespace {

struct RunOptions {
  std::string scenario;
  std::string out;
  bool baseline = false;
  std::optional<std::uint64_t> seed;
  bool timing = false;
  ahqp::cli::RobotRunOptions robot;
  bool video = false;
};

const ahqp::cli::CommandRegistrar kRegistrar([](CLI::App& root, int& exit_code) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* command = root.add_subcommand("run", "Run a simulated scenario (scenarios/*.yaml)");
  command->footer(ahqp::cli::run_exit_help());
  command->add_option("SCENARIO", options->scenario, "Scenario file (YAML)")->required();
  command->add_option("--out", options->out, "Output folder")->required();
  command->add_flag("--baseline", options->baseline,
                    "Also run it with the supervisor off (fixed stiffness) for comparison");
  command->add_option("--seed", options->seed, "Seed (default: the scenario's)");
  command->add_flag("--timing", options->timing,
                    "Write each tick's measured solve time into log.csv's solve_us column (the log "
                    "is then no longer bit-identical from run to run; without it the column is 0)");
  command->add_option("--robot", options->robot.robot,
                      "franka:HOST: run the controller through libfranka on the Panda (or "
                      "ahqp franka-sim) at HOST instead of the simulator (docs/franka.md)");
  command->add_flag(
      "--enforce-realtime", options->robot.enforce_realtime,
      "With --robot: require a real-time kernel (libfranka's RealtimeConfig::kEnforce)");
  command->add_flag("--error-recovery", options->robot.error_recovery,
                    "With --robot: automatic error recovery before the run and after a reflex");
  command->add_option("--cutoff-frequency", options->robot.cutoff_frequency,
                      "With --robot: low-pass cutoff (Hz, in (0, 1000]; 1000 = off) of the "
                      "torque command, libfranka's control() filter; default 100 "
                      "(franka::kDefaultCutoffFrequency)");
  command->add_flag("--video", options->video,
                    "Also write DIR/run.mp4 (H.264, 30 fps, the snapshots' camera and overlays; "
                    "needs ffmpeg)");
  command->callback([options, &exit_code] {
    if (options->robot.robot.empty() && !options->robot.cutoff_frequency.empty()) {
      std::fprintf(stderr, "ahqp run: --cutoff-frequency needs --robot franka:HOST\n");
      exit_code = 1;
      return;
    }
    if (!options->robot.robot.empty()) {
      exit_code = ahqp::cli::run_on_robot_command("ahqp run", options->scenario, options->out,
                                                  options->robot);
      return;
    }
    exit_code = ahqp::cli::run_scenario_command("ahqp run", options->scenario, options->out,
                                                options->baseline, options->seed, options->timing,
                                                options->video);
  });
});

}  // namespace
