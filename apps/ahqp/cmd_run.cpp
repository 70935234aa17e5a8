// `ahqp run SCENARIO.yaml --out DIR [--baseline] [--seed S]`: runs a simulated scenario and writes
// log.csv, metrics.json, the plots and the snapshots into DIR (DESIGN.md's contract).
#include "command_registry.hpp"
#include "scenario_command.hpp"

#include <memory>

namespace {

struct RunOptions {
  std::string scenario;
  std::string out;
  bool baseline = false;
  std::optional<std::uint64_t> seed;
};

const ahqp::cli::CommandRegistrar kRegistrar([](CLI::App& root, int& exit_code) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* command = root.add_subcommand("run", "Run a simulated scenario (scenarios/*.yaml)");
  command->add_option("SCENARIO", options->scenario, "Scenario file (YAML)")->required();
  command->add_option("--out", options->out, "Output folder")->required();
  command->add_flag("--baseline", options->baseline,
                    "Also run it with the supervisor off (fixed stiffness) for comparison");
  command->add_option("--seed", options->seed, "Seed (default: the scenario's)");
  command->callback([options, &exit_code] {
    exit_code = ahqp::cli::run_scenario_command("ahqp run", options->scenario, options->out,
                                                options->baseline, options->seed);
  });
});

}  // namespace
