// `ahqp soak --ticks N --seed S [--episode-ticks E] [--model FILE] [--scene FILE] [--details]`:
// randomised episodes of the controller against the plant with injected faults (DESIGN.md's
// contract). Prints one JSON object: ticks, faults_injected, faults_unhandled, limit_violations,
// nan_torques, safe_state_entries, worst_tick_us, then the other figures of faults::SoakReport.
#include "command_registry.hpp"

#include <ahqp/faults/soak_runner.hpp>
#include <ahqp/robot/robot_model.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct SoakOptions {
  long ticks = 10000;
  unsigned long long seed = 1;
  int episode_ticks = 2500;
  std::string model;
  std::string scene;
  bool details = false;
  long log_episode = -1;
  std::string log_file;
  std::vector<std::string> kinds;
  double fault_probability = ahqp::faults::SoakSettings{}.fault_probability;
};

nlohmann::ordered_json to_json(const ahqp::faults::SoakReport& r, bool details) {
  using ahqp::faults::EpisodeFault;
  nlohmann::ordered_json out;
  out["ticks"] = r.ticks;
  out["faults_injected"] = r.faults_injected;
  out["faults_unhandled"] = r.faults_unhandled;
  out["limit_violations"] = r.limit_violations;
  out["nan_torques"] = r.nan_torques;
  out["safe_state_entries"] = r.safe_state_entries;
  out["worst_tick_us"] = r.worst_tick_us;
  out["median_tick_us"] = r.median_tick_us;
  out["episodes"] = r.episodes;
  out["max_limit_excess"] = r.max_excess;
  out["unexpected_safe_states"] = r.unexpected_safe_states;
  out["tau_saturated_ticks"] = r.tau_saturated_ticks;
  out["rate_limited_ticks"] = r.rate_limited_ticks;
  out["solver_iteration_limits"] = r.solver_iteration_limits;
  out["plant_faults"] = r.plant_faults;
  nlohmann::ordered_json by_kind = nlohmann::ordered_json::object();
  for (int k = 1; k < ahqp::faults::kNumEpisodeFaults; ++k) {
    const auto kind = static_cast<EpisodeFault>(k);
    by_kind[std::string(to_string(kind))] = {{"injected", r.injected_by_kind[k]},
                                             {"unhandled", r.unhandled_by_kind[k]},
                                             {"limit_violations", r.violations_by_kind[k]},
                                             {"switched", r.switched_by_kind[k]},
                                             {"max_deviation", r.max_deviation_by_kind[k]},
                                             {"tau_saturated_ticks", r.tau_saturated_by_kind[k]},
                                             {"rate_limited_ticks", r.rate_limited_by_kind[k]}};
  }
  by_kind["none"] = {{"episodes", r.episodes - r.faults_injected},
                     {"limit_violations", r.violations_by_kind[0]},
                     {"switched", r.switched_by_kind[0]},
                     {"max_deviation", r.max_deviation_by_kind[0]},
                     {"tau_saturated_ticks", r.tau_saturated_by_kind[0]},
                     {"rate_limited_ticks", r.rate_limited_by_kind[0]}};
  out["faults"] = by_kind;
  out["violations_by_quantity"] = r.violations_by_quantity;
  out["violations_at_safe_state_entry"] = r.violations_at_safe_state_entry;
  // Recovery from disturbances and the braking mode (issue 11, docs/reliability.md).
  out["max_measured_speed_ratio"] = r.max_measured_speed_ratio;
  out["peak_measured_speed_ratio"] = r.peak_measured_speed_ratio;
  out["max_saturated_run_ticks"] = r.max_saturated_run_ticks;
  out["peak_saturated_run_ticks"] = r.peak_saturated_run_ticks;
  out["max_time_to_rest_s"] = r.max_time_to_rest_s;
  out["disturbances"] = r.disturbances;
  out["disturbances_not_at_rest"] = r.disturbances_not_at_rest;
  out["episodes_not_recovered"] = r.episodes_not_recovered;
  out["braking_entries"] = r.braking_entries;
  out["braking_exits"] = r.braking_exits;
  out["braking_ticks"] = r.braking_ticks;
  out["episodes_ending_braked"] = r.episodes_ending_braked;
  for (int k = 0; k < ahqp::faults::kNumEpisodeFaults; ++k) {
    auto& entry = out["faults"][std::string(to_string(static_cast<EpisodeFault>(k)))];
    entry["max_measured_speed_ratio"] = r.max_speed_ratio_by_kind[k];
    entry["max_saturated_run_ticks"] = r.max_saturated_run_by_kind[k];
  }
  char digest[17];
  std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(r.digest));
  out["digest"] = digest;
  if (details) {
    nlohmann::ordered_json unhandled = nlohmann::ordered_json::array();
    for (const auto& u : r.unhandled) {
      unhandled.push_back(
          {{"episode", u.episode}, {"fault", to_string(u.fault)}, {"what", u.what}});
    }
    out["unhandled"] = unhandled;
    out["violation_examples"] = r.violation_examples;
    out["not_recovered"] = r.not_recovered;
  }
  return out;
}

const ahqp::cli::CommandRegistrar kRegistrar([](CLI::App& root, int& exit_code) {
  auto options = std::make_shared<SoakOptions>();
  CLI::App* soak = root.add_subcommand(
      "soak", "Randomised episodes with injected faults against the simulated Panda");
  // Readable ranges (CLI::PositiveNumber printed its upper end as a 309-digit number).
  soak->add_option("--ticks", options->ticks, "Control ticks to run (1 kHz)")
      ->check(CLI::Range(1L, 2000000000L));
  soak->add_option("--seed", options->seed, "Seed of every random draw (a whole number >= 0)")
      ->check(CLI::Validator(
          [](std::string& text) {
            // An unsigned option reads "-1" as 2^64 - 1; a negative seed is a mistake.
            return text.find_first_not_of("0123456789") == std::string::npos && !text.empty()
                       ? std::string()
                       : "expected a whole number >= 0, got '" + text + "'";
          },
          "SEED"));
  soak->add_option("--episode-ticks", options->episode_ticks, "Ticks per episode (>= 1500)")
      ->check(CLI::Range(1500, 100000000));
  soak->add_option("--model", options->model, "Robot folder or model file (default: models/panda)");
  soak->add_option("--scene", options->scene, "Plant scene (default: the robot folder's scene)");
  soak->add_flag("--details", options->details, "Also list unhandled faults and violations");
  soak->add_option("--kinds", options->kinds,
                   "Draw the faults from these kinds only (names as in the report's 'faults'; "
                   "default: every kind)")
      ->delimiter(',');
  soak->add_option("--fault-probability", options->fault_probability,
                   "Probability that an episode carries a fault")
      ->check(CLI::Range(0.0, 1.0));
  soak->add_option("--log-episode", options->log_episode,
                   "Write this episode's log (counted from 0) to --log-file, to trace it");
  soak->add_option("--log-file", options->log_file, "Where --log-episode writes (log.csv columns)");
  soak->callback([options, &exit_code] {
    try {
      ahqp::faults::SoakSettings settings;
      settings.ticks = options->ticks;
      settings.seed = options->seed;
      settings.episode_ticks = options->episode_ticks;
      settings.log_episode = options->log_episode;
      settings.fault_probability = options->fault_probability;
      for (const std::string& name : options->kinds) {
        bool found = false;
        for (int k = 1; k < ahqp::faults::kNumEpisodeFaults; ++k) {
          const auto kind = static_cast<ahqp::faults::EpisodeFault>(k);
          if (to_string(kind) == name) {
            settings.kinds.push_back(kind);
            found = true;
          }
        }
        if (!found) throw std::invalid_argument("--kinds: unknown fault kind '" + name + "'");
      }
      settings.log_file = options->log_file;
      if ((options->log_episode >= 0) != !options->log_file.empty()) {
        throw std::invalid_argument("--log-episode and --log-file go together");
      }
      const long episodes =
          (options->ticks + options->episode_ticks - 1) / static_cast<long>(options->episode_ticks);
      if (options->log_episode >= episodes) {
        throw std::invalid_argument("--log-episode " + std::to_string(options->log_episode) +
                                    ": the soak runs " + std::to_string(episodes) +
                                    " episode(s), 0 to " + std::to_string(episodes - 1) +
                                    " (run it with --ticks (N+1) x --episode-ticks)");
      }
      settings.model_file =
          options->model.empty() ? ahqp::cli::default_robot_dir() : options->model;
      settings.scene_file =
          options->scene.empty()
              ? ahqp::robot::RobotModel::load(settings.model_file).description().scene.string()
              : options->scene;
      const ahqp::faults::SoakReport report = ahqp::faults::run_soak(settings);
      std::printf("%s\n", to_json(report, options->details).dump(2).c_str());
      exit_code = 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ahqp soak: %s\n", e.what());
      exit_code = 1;
    }
  });
});

}  // namespace
