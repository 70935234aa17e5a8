// A short scenario run: the log has the contract's columns and one row per tick, metrics.json
// has the common and the kind's fields, the run is deterministic, and the figures agree with
// quantities recomputed here from the log.
#include <ahqp/analysis/recovery.hpp>
#include <ahqp/analysis/run_log.hpp>
#include <ahqp/scenario/scenario_file.hpp>
#include <ahqp/scenario/scenario_metrics.hpp>
#include <ahqp/scenario/scenario_outputs.hpp>
#include <ahqp/scenario/scenario_runner.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using namespace ahqp;

const fs::path kData = AHQP_SCENARIO_TEST_DATA;

const scenario::Scenario& short_scenario() {
  static const scenario::Scenario s = scenario::load_scenario(kData / "short_push.yaml");
  return s;
}

const scenario::RunResult& short_run() {
  static const scenario::RunResult run = scenario::run_scenario(short_scenario());
  return run;
}

TEST(ScenarioRun, CompletesWithOneRowPerTick) {
  const scenario::RunResult& run = short_run();
  EXPECT_TRUE(run.failure.empty()) << run.failure;
  ASSERT_EQ(run.log.samples.size(), 1500u);
  EXPECT_EQ(run.log.num_joints, 7);
  for (std::size_t k = 1; k < run.log.samples.size(); ++k) {
    ASSERT_NEAR(run.log.samples[k].t - run.log.samples[k - 1].t, 1e-3, 1e-12);
  }
  EXPECT_TRUE(run.tau_dev.empty());  // a figure of lift and reach-interrupted only
}

TEST(ScenarioRun, RecoveryFiguresOfAStridedRunCoverEveryTick) {
  // A run that keeps every 16th row only (as a run beyond 30 s does with max_kept_rows = 30000):
  // metrics.json's recovery figures are those of the whole streamed log, recomputed here from
  // log.csv; the kept rows alone would time the rest after the push to 16 ms.
  const fs::path dir = fs::temp_directory_path() / "ahqp_scenario_run_strided";
  fs::create_directories(dir);
  scenario::RunOptions options;
  options.log_file = dir / "log.csv";
  options.max_kept_rows = 97;
  const scenario::RunResult run = scenario::run_scenario(short_scenario(), options);
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  ASSERT_EQ(run.log_stride, 16);
  const analysis::RunLog full = analysis::read_run_log(dir / "log.csv");
  ASSERT_EQ(full.samples.size(), 1500u);
  const analysis::RecoverySettings settings = scenario::recovery_settings(short_scenario());
  const analysis::RecoveryReport exact = analysis::recovery_figures(full, run.limits, settings);
  const analysis::RecoveryReport strided =
      analysis::recovery_figures(run.log, run.limits, settings);
  const auto m = scenario::scenario_metrics(short_scenario(), run);
  EXPECT_EQ(m["disturbances"].get<int>(), exact.disturbances);
  EXPECT_EQ(exact.disturbances, 1);
  EXPECT_NEAR(m["max_time_to_rest_s"].get<double>(), exact.max_time_to_rest_s, 1e-9);
  EXPECT_NEAR(m["peak_measured_speed_ratio"].get<double>(), exact.peak_measured_speed_ratio, 1e-9);
  EXPECT_NEAR(m["max_measured_speed_ratio"].get<double>(), exact.max_measured_speed_ratio, 1e-9);
  EXPECT_EQ(m["max_saturated_run_ticks"].get<int>(), exact.max_saturated_run_ticks);
  EXPECT_EQ(m["peak_saturated_run_ticks"].get<int>(), exact.peak_saturated_run_ticks);
  EXPECT_EQ(m["disturbances_not_at_rest"].get<int>(), exact.disturbances_not_at_rest);
  EXPECT_EQ(m["braking_ticks"].get<int>(), exact.braking_ticks);
  std::printf("time to rest: %.3f s over every tick, %.3f s over the kept rows\n",
              exact.max_time_to_rest_s, strided.max_time_to_rest_s);
  EXPECT_GT(exact.max_time_to_rest_s, 0.0);
  EXPECT_NE(exact.max_time_to_rest_s, strided.max_time_to_rest_s);  // what the stride changed
  fs::remove_all(dir);
}

TEST(ScenarioRun, LogFileHasTheContractColumns) {
  const fs::path dir = fs::temp_directory_path() / "ahqp_scenario_run_test";
  scenario::OutputSettings settings;
  settings.snapshots = false;
  settings.plots = false;
  const scenario::WrittenOutputs out =
      scenario::write_outputs(short_scenario(), short_run(), nullptr, dir, settings);
  std::ifstream in(dir / "log.csv");
  std::string header;
  std::getline(in, header);
  // The contract's columns, spelled out here independently of run_log_columns().
  std::string expected = "t,behaviour";
  for (const char* group : {"q_", "dq_", "q_d_", "dq_d_", "tau_"}) {
    for (int i = 1; i <= 7; ++i) expected += "," + std::string(group) + std::to_string(i);
  }
  for (const char* p : {"x_a_", "x_d_"}) {
    for (const char* c : {"x", "y", "z", "qw", "qx", "qy", "qz"}) {
      expected += "," + std::string(p) + c;
    }
  }
  for (int i = 1; i <= 6; ++i) expected += ",xdot_d_" + std::to_string(i);
  expected += ",f_h_x,f_h_y,f_h_z,solve_us,status";
  EXPECT_EQ(header, expected);
  const analysis::RunLog back = analysis::read_run_log(dir / "log.csv");
  EXPECT_EQ(back.samples.size(), short_run().log.samples.size());
  EXPECT_TRUE(fs::exists(dir / "metrics.json"));
  const nlohmann::ordered_json m =
      nlohmann::ordered_json::parse(std::ifstream(dir / "metrics.json"));
  for (const char* key :
       {"duration_s", "ticks", "realtime_factor", "max_limit_violation", "limit_violations",
        "tau_saturated_ticks", "rate_limited_ticks", "max_solve_us", "switches", "seed", "switched",
        "max_deviation_mm", "return_error_mm", "x_d_shift_mm"}) {
    EXPECT_TRUE(m.contains(key)) << key;
  }
  EXPECT_EQ(m["ticks"].get<int>(), 1500);
  EXPECT_EQ(m["seed"].get<int>(), 7);
  EXPECT_NEAR(m["duration_s"].get<double>(), 1.5, 1e-9);
  EXPECT_GE(m["realtime_factor"].get<double>(), 0.0);
}

TEST(ScenarioRun, SameSeedGivesIdenticalLogs) {
  const scenario::RunResult again = scenario::run_scenario(short_scenario());
  const analysis::RunLog& a = short_run().log;
  const analysis::RunLog& b = again.log;
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const analysis::RunLogSample& x = a.samples[k];
    const analysis::RunLogSample& y = b.samples[k];
    // Every logged quantity, bit for bit (solve_us is 0 without RunOptions::log_solve_time).
    ASSERT_EQ(x.t, y.t);
    ASSERT_EQ(x.behaviour, y.behaviour);
    ASSERT_TRUE(x.q == y.q && x.dq == y.dq && x.q_d == y.q_d && x.dq_d == y.dq_d) << k;
    ASSERT_TRUE(x.tau == y.tau && x.x_a == y.x_a && x.x_d == y.x_d && x.xdot_d == y.xdot_d) << k;
    ASSERT_TRUE(x.f_h == y.f_h) << k;
    ASSERT_EQ(x.status, y.status);
    ASSERT_EQ(x.solve_us, y.solve_us);
  }
  // Another seed changes the noise, hence the log.
  scenario::RunOptions other;
  other.seed = 8;
  const scenario::RunResult different = scenario::run_scenario(short_scenario(), other);
  EXPECT_EQ(different.seed, 8u);
  EXPECT_FALSE(different.log.samples[100].q == a.samples[100].q);
}

TEST(ScenarioRun, PushMovesTheToolAndMetricsAgreeWithTheLog) {
  const scenario::RunResult& run = short_run();
  const nlohmann::ordered_json m = scenario::scenario_metrics(short_scenario(), run);
  // Recompute the largest deviation from the position at the push's start from the plant's
  // (noise-free) tool positions.
  const auto& s = run.log.samples;
  ASSERT_EQ(run.tool_position.size(), s.size());
  const Eigen::Vector3d p0 = run.tool_position[500];
  double deviation = 0.0;
  for (std::size_t k = 500; k < s.size(); ++k) {
    deviation = std::max(deviation, (run.tool_position[k] - p0).norm());
  }
  EXPECT_NEAR(m["max_deviation_mm"].get<double>(), 1e3 * deviation, 1e-9);
  // The plant's tool point and the controller's x_a (its own model at the noisy measured q, noise
  // 1e-5 rad) agree to well under a millimetre: the two models describe the same arm.
  for (std::size_t k = 0; k < s.size(); ++k) {
    ASSERT_LT((run.tool_position[k] - s[k].x_a.head<3>()).norm(), 5e-4) << k;
  }
  // A 20 N push of 0.1 s moves a stiff arm by a visible but small amount.
  EXPECT_GT(deviation, 1e-4);
  EXPECT_LT(deviation, 0.05);
  // The person's force is zero in a scenario without a person.
  for (const auto& sample : s) ASSERT_EQ(sample.f_h.norm(), 0.0);
}

}  // namespace
