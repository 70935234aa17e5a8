// `ahqp check LOG.csv [--limits FILE] [--model FILE]`: replays a run's log against the robot's
// limits (DESIGN.md's limits rule, docs/limits.md) and prints the report as JSON. Exit status: 0
// the log was checked (the report says whether it holds the limits), 1 bad input (unreadable file,
// a malformed row, a header without rows, a broken time column, a model or limits file error).
// The t column must step by the run's control period: --dt, else metrics.json's dt_s beside the
// log (written by the run), else ahqp's control period of 1 ms.
#include "command_registry.hpp"

#include <ahqp/analysis/limit_checker.hpp>
#include <ahqp/analysis/run_log.hpp>
#include <ahqp/robot/robot_model.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace {

// ahqp's control period (s): every run, the soak and the libfranka callback tick at 1 kHz.
constexpr double kControlPeriod = 1e-3;

struct Period {
  double dt = kControlPeriod;
  std::string source = "the control period (1 ms)";
};

// The period the log must have: --dt, else the dt_s of the run's metrics.json beside the log,
// else 1 ms. A metrics.json that is not a run's (unreadable, no dt_s) is not used.
Period expected_period(const std::filesystem::path& log, double given) {
  Period p;
  if (given > 0.0) {
    p.dt = given;
    p.source = "--dt";
    return p;
  }
  const std::filesystem::path metrics = log.parent_path() / "metrics.json";
  std::ifstream in(metrics);
  if (!in) return p;
  const nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
  if (m.is_object() && m.contains("dt_s") && m["dt_s"].is_number()) {
    const double dt = m["dt_s"].get<double>();
    if (std::isfinite(dt) && dt > 0.0) {
      p.dt = dt;
      p.source = metrics.string();
    }
  }
  return p;
}

struct CheckOptions {
  std::string log;
  std::string limits;
  std::string model;
  double dt = 0.0;
};

nlohmann::ordered_json check(const CheckOptions& options) {
  using namespace ahqp;
  const std::filesystem::path model_file = options.model.empty()
                                               ? std::filesystem::path(cli::default_robot_dir())
                                               : std::filesystem::path(options.model);
  const robot::RobotModel model = robot::RobotModel::load(model_file, options.limits);
  const analysis::RunLog log = analysis::read_run_log(options.log);
  if (log.num_joints != model.num_joints()) {
    throw std::runtime_error(options.log + " has " + std::to_string(log.num_joints) +
                             " joints, the model " + model_file.string() + " has " +
                             std::to_string(model.num_joints()));
  }
  // The rates are finite differences over t: a row out of time order would hide a jump.
  // The period is the run's (not the log's median step: a log at a constant 2 ms would pass).
  const Period expected = expected_period(options.log, options.dt);
  const double period = analysis::check_time_column(log, options.log, expected.dt);
  const analysis::LimitCheckReport report = analysis::check_limits(log, model.limits());
  nlohmann::ordered_json out;
  out["ticks"] = report.ticks;
  // One entry of `violations` or `measured_beyond_range`.
  const auto entries = [&](const std::vector<analysis::LimitViolation>& list) {
    nlohmann::ordered_json items = nlohmann::ordered_json::array();
    for (const analysis::LimitViolation& v : list) {
      nlohmann::ordered_json item;
      item["tick"] = v.tick;
      item["joint"] = v.joint;
      item["joint_name"] = v.joint >= 0 ? model.joint_names()[static_cast<std::size_t>(v.joint)]
                                        : std::string("tool");
      item["quantity"] = v.quantity;
      item["value"] = v.value;
      item["limit"] = v.limit;
      item["excess"] = v.excess;
      items.push_back(item);
    }
    return items;
  };
  out["violations"] = entries(report.violations);
  out["violation_count"] = report.violation_count;
  out["max_excess"] = report.max_excess;
  out["tau_saturated_ticks"] = report.tau_saturated_ticks;
  out["rate_limited_ticks"] = report.rate_limited_ticks;
  out["measured_velocity_over_limit_ticks"] = report.measured_velocity_over_limit_ticks;
  out["measured_position_out_of_range_ticks"] = report.measured_position_out_of_range_ticks;
  out["measured_beyond_range"] = entries(report.measured_beyond_range);
  out["period_s"] = period;
  out["period_source"] = expected.source;
  return out;
}

const ahqp::cli::CommandRegistrar kRegistrar([](CLI::App& root, int& exit_code) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* command =
      root.add_subcommand("check", "Replay a run's log.csv against the robot's limits (JSON)");
  command->footer(
      "Exit status: 0 the log was checked (violations, if any, are in the report); 1 bad input "
      "(unreadable or malformed log, no data rows, a time column that is not monotonic with the "
      "run's period, a bad model or limits file). The period: --dt, else dt_s of metrics.json "
      "beside the log, else 1 ms.");
  command->add_option("LOG", options->log, "The run's log.csv")->required();
  command->add_option("--limits", options->limits,
                      "Limits file (default: limits.yaml beside the model)");
  command->add_option("--model", options->model,
                      "Robot folder or model file for the joint ranges (default: models/panda)");
  command
      ->add_option("--dt", options->dt,
                   "Expected control period (s) of the t column (default: dt_s of metrics.json "
                   "beside the log, else 0.001)")
      ->check(CLI::PositiveNumber);
  command->callback([options, &exit_code] {
    try {
      std::printf("%s\n", check(*options).dump(2).c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ahqp check: %s\n", e.what());
      exit_code = 1;
    }
  });
});

}  // namespace
