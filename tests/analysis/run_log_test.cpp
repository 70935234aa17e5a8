#include <ahqp/analysis/run_log.hpp>

#include "log_fixtures.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace ahqp::analysis {
namespace {

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("ahqp_test_" + name);
}

TEST(RunLogColumns, FollowTheContract) {
  const std::vector<std::string> c = run_log_columns(7);
  ASSERT_EQ(c.size(), 2u + 5u * 7u + 7u + 7u + 6u + 3u + 2u);
  EXPECT_EQ(c.front(), "t");
  EXPECT_EQ(c[1], "behaviour");
  EXPECT_EQ(c[2], "q_1");
  EXPECT_EQ(c[2 + 7], "dq_1");
  EXPECT_EQ(c[2 + 14], "q_d_1");
  EXPECT_EQ(c[2 + 21], "dq_d_1");
  EXPECT_EQ(c[2 + 28], "tau_1");
  EXPECT_EQ(c[2 + 35], "x_a_x");
  EXPECT_EQ(c[2 + 35 + 3], "x_a_qw");
  EXPECT_EQ(c[2 + 42], "x_d_x");
  EXPECT_EQ(c[2 + 49], "xdot_d_1");
  EXPECT_EQ(c[2 + 55], "f_h_x");
  EXPECT_EQ(c[c.size() - 2], "solve_us");
  EXPECT_EQ(c.back(), "status");
}

TEST(RunLog, RoundTripKeepsFifteenDigits) {
  const RunLog log = testing::cosine_run(0.1, 2.0, 50);
  const auto file = temp_file("roundtrip.csv");
  write_run_log(log, file);
  const RunLog back = read_run_log(file);
  ASSERT_EQ(back.num_joints, 7);
  ASSERT_EQ(back.samples.size(), log.samples.size());
  for (std::size_t k = 0; k < log.samples.size(); ++k) {
    const RunLogSample& a = log.samples[k];
    const RunLogSample& b = back.samples[k];
    EXPECT_NEAR(a.t, b.t, 1e-15);
    EXPECT_EQ(a.behaviour, b.behaviour);
    EXPECT_EQ(a.status, b.status);
    EXPECT_LE((a.q_d - b.q_d).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((a.dq_d - b.dq_d).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((a.tau - b.tau).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LE((a.xdot_d - b.xdot_d).cwiseAbs().maxCoeff(), 1e-15);
  }
  std::filesystem::remove(file);
}

TEST(RunLog, MalformedFilesNameFileLineAndColumn) {
  const auto file = temp_file("bad.csv");
  write_run_log(testing::cosine_run(0.1, 2.0, 3), file);
  // Corrupt one number on the second data row (line 3).
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  in.close();
  const auto comma = lines[2].find(',', lines[2].find(',') + 1);
  lines[2].replace(comma + 1, 1, "x");
  std::ofstream(file) << lines[0] << '\n' << lines[1] << '\n' << lines[2] << '\n';
  try {
    read_run_log(file);
    FAIL() << "no error";
  } catch (const RunLogError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("line 3"), std::string::npos) << what;
    EXPECT_NE(what.find("q_1"), std::string::npos) << what;
  }
  std::ofstream(file) << "t,behaviour,q_1\n0,free,1\n";
  EXPECT_THROW(read_run_log(file), RunLogError);  // the other columns are missing
  std::filesystem::remove(file);
  EXPECT_THROW(read_run_log(file), RunLogError);  // no file
}

}  // namespace
}  // namespace ahqp::analysis
