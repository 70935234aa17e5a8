#include <ahqp/render/log_plots.hpp>

#include "log_fixtures.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace ahqp::render {
namespace {

TEST(LogPlots, WritesTheFourFiguresWithTheFreeIntervalsMarked) {
  analysis::RunLog log = analysis::testing::cosine_run(0.05, 3.0, 2000);
  for (std::size_t k = 800; k < 1400; ++k) log.samples[k].behaviour = "free";
  const auto dir = std::filesystem::temp_directory_path() / "ahqp_test_plots";
  std::filesystem::remove_all(dir);
  PlotSettings settings;
  settings.title = "test";
  const auto pngs = write_log_plots(log, dir, settings, &log);
  ASSERT_EQ(pngs.size(), 4u);
  for (const auto& png : pngs) {
    ASSERT_TRUE(std::filesystem::exists(png)) << png;
    EXPECT_GT(std::filesystem::file_size(png), 5000u) << png;
  }
  std::ifstream script(dir / "plots.gp");
  std::stringstream text;
  text << script.rdbuf();
  // One shaded interval from the first free tick to the first constrained tick after it.
  EXPECT_NE(text.str().find("rect from 0.8, graph 0 to 1.4, graph 1"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(LogPlots, AMissingProgramIsAnError) {
  const analysis::RunLog log = analysis::testing::cosine_run(0.05, 3.0, 10);
  PlotSettings settings;
  settings.gnuplot = "/nonexistent/gnuplot";
  EXPECT_THROW(
      write_log_plots(log, std::filesystem::temp_directory_path() / "ahqp_test_plots2", settings),
      std::runtime_error);
  EXPECT_THROW(write_log_plots(analysis::RunLog{}, std::filesystem::temp_directory_path()),
               std::runtime_error);
}

}  // namespace
}  // namespace ahqp::render
