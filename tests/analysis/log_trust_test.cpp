// Issue 11 items 5 and 6: the checker trusts nothing (the t column, a header-only log, measured
// positions beyond their range), the streamed checker agrees with the whole-log one, and a log
// that cannot be written whole (a full disk: /dev/full) is an error, not a silent short file.
#include "log_fixtures.hpp"

#include <ahqp/analysis/limit_checker.hpp>
#include <ahqp/analysis/run_log.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace ahqp::analysis {
namespace {

namespace fs = std::filesystem;

std::string time_error(const RunLog& log, double dt = 0.0) {
  try {
    check_time_column(log, "log.csv", dt);
  } catch (const RunLogError& e) {
    return e.what();
  }
  return "";
}

TEST(LogTrust, AGoodTimeColumnGivesItsPeriod) {
  const RunLog log = testing::cosine_run(0.1, 2.0, 500);
  EXPECT_NEAR(check_time_column(log, "log.csv"), 1e-3, 1e-15);
  EXPECT_NEAR(check_time_column(log, "log.csv", 1e-3), 1e-3, 1e-15);
  // The same rows written and read back (15 digits) still pass.
  const fs::path file = fs::temp_directory_path() / "ahqp_log_trust_good.csv";
  write_run_log(testing::cosine_run(0.1, 2.0, 3000), file);
  EXPECT_NO_THROW(check_time_column(read_run_log(file), file));
}

TEST(LogTrust, ARowOutOfTimeIsAnErrorNamingItsLine) {
  for (const double bad : {1000.0, 0.0, 0.1995, 0.2015}) {
    RunLog log = testing::cosine_run(0.1, 2.0, 500);
    log.samples[200].t = bad;  // row 201, line 202
    const std::string message = time_error(log);
    EXPECT_NE(message.find("log.csv: line 202 (row 201): column 't': expected 0.2"),
              std::string::npos)
        << bad << ": " << message;
  }
  RunLog repeated = testing::cosine_run(0.1, 2.0, 500);
  repeated.samples.erase(repeated.samples.begin() + 300);  // a missing tick
  EXPECT_NE(time_error(repeated).find("line 302"), std::string::npos);
  RunLog nan = testing::cosine_run(0.1, 2.0, 50);
  nan.samples[10].t = std::nan("");
  EXPECT_NE(time_error(nan).find("expected a finite time"), std::string::npos);
  RunLog negative = testing::cosine_run(0.1, 2.0, 50);
  for (auto& s : negative.samples) s.t -= 1.0;
  EXPECT_NE(time_error(negative).find("expected a time >= 0"), std::string::npos);
  // A given period that the log does not have.
  EXPECT_NE(time_error(testing::cosine_run(0.1, 2.0, 50), 2e-3).find("line 3"), std::string::npos);
}

TEST(LogTrust, AHeaderOnlyLogIsRefused) {
  const fs::path file = fs::temp_directory_path() / "ahqp_log_trust_header.csv";
  RunLog empty;
  empty.num_joints = 7;
  write_run_log(empty, file);
  const RunLog read = read_run_log(file);
  EXPECT_NE(time_error(read).find("no data rows"), std::string::npos);
}

TEST(LogTrust, ADuplicatedColumnIsRefused) {
  // A second tau_1 column of zeros after the real one: read by name, it replaced the commanded
  // torques, and a torque beyond its limit went unreported.
  const fs::path good = fs::temp_directory_path() / "ahqp_log_trust_dup_good.csv";
  RunLog log = testing::cosine_run(0.1, 2.0, 20);
  log.samples[5].tau[0] = 500.0;  // beyond τ_max
  write_run_log(log, good);
  std::ifstream in(good);
  const fs::path bad = fs::temp_directory_path() / "ahqp_log_trust_dup.csv";
  std::ofstream out(bad);
  std::string line;
  for (bool first = true; std::getline(in, line); first = false)
    out << line << (first ? ",tau_1" : ",0") << "\n";
  out.close();
  EXPECT_GT(check_limits(read_run_log(good), testing::panda_like_limits()).violation_count, 0);
  try {
    read_run_log(bad);
    ADD_FAILURE() << "a log with two tau_1 columns was read";
  } catch (const RunLogError& e) {
    EXPECT_NE(
        std::string(e.what()).find("ahqp_log_trust_dup.csv: line 1: column 'tau_1' appears twice"),
        std::string::npos)
        << e.what();
  }
}

TEST(LogTrust, MeasuredPositionsBeyondTheirRangeAreReported) {
  const robot::JointLimits limits = testing::panda_like_limits();
  RunLog log = testing::cosine_run(0.05, 2.0, 400);
  EXPECT_EQ(check_limits(log, limits).measured_position_out_of_range_ticks, 0);
  log.samples[100].q[3] = 0.2;  // joint 4 above its upper limit -0.0698
  log.samples[101].q[3] = 0.2;
  log.samples[250].q[0] = -3.5;  // joint 1 below -2.8973
  const LimitCheckReport report = check_limits(log, limits);
  EXPECT_EQ(report.measured_position_out_of_range_ticks, 3);
  ASSERT_GE(report.measured_beyond_range.size(), 3u);
  EXPECT_EQ(report.measured_beyond_range[0].tick, 100);
  EXPECT_EQ(report.measured_beyond_range[0].joint, 3);
  EXPECT_EQ(report.measured_beyond_range[0].quantity, "q");
  EXPECT_DOUBLE_EQ(report.measured_beyond_range[0].limit, -0.0698);
  EXPECT_EQ(report.measured_beyond_range[2].tick, 250);
  EXPECT_DOUBLE_EQ(report.measured_beyond_range[2].limit, -2.8973);
  // Measured values are reported, not counted as violations (DESIGN.md's limits rule).
  EXPECT_EQ(report.violation_count,
            check_limits(testing::cosine_run(0.05, 2.0, 400), limits).violation_count);
}

TEST(LogTrust, TheStreamedCheckerAgreesWithTheWholeLogCheck) {
  const robot::JointLimits limits = testing::panda_like_limits();
  for (const bool at_rest : {true, false}) {
    LimitCheckSettings settings;
    settings.at_rest_before_start = at_rest;
    // Fast enough to break the acceleration and jerk limits on some ticks.
    const RunLog log = testing::cosine_run(0.3, 9.0, 800);
    const LimitCheckReport whole = check_limits(log, limits, settings);
    ASSERT_GT(whole.violation_count, 0);
    LimitChecker checker(limits, 7, settings);
    for (const RunLogSample& s : log.samples) checker.add(s);
    const LimitCheckReport& streamed = checker.finish();
    EXPECT_EQ(streamed.ticks, whole.ticks);
    EXPECT_EQ(streamed.violation_count, whole.violation_count);
    EXPECT_EQ(streamed.max_excess, whole.max_excess);
    ASSERT_EQ(streamed.violations.size(), whole.violations.size());
    for (std::size_t i = 0; i < whole.violations.size(); ++i) {
      EXPECT_EQ(streamed.violations[i].tick, whole.violations[i].tick);
      EXPECT_EQ(streamed.violations[i].quantity, whole.violations[i].quantity);
      EXPECT_EQ(streamed.violations[i].value, whole.violations[i].value);
    }
  }
}

TEST(LogTrust, AFullDiskIsAWriteErrorNotAShortFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  // A log small enough to sit in the stdio buffer until the file is closed.
  const RunLog log = testing::cosine_run(0.1, 2.0, 3);
  try {
    write_run_log(log, "/dev/full");
    FAIL() << "writing to /dev/full succeeded";
  } catch (const RunLogError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: write error"), std::string::npos) << e.what();
  }
  RunLogWriter writer("/dev/full", 7);
  for (const RunLogSample& s : testing::cosine_run(0.1, 2.0, 5000).samples) writer.write(s);
  EXPECT_THROW(writer.close(), RunLogError);
  EXPECT_TRUE(writer.failed());
}

}  // namespace
}  // namespace ahqp::analysis
