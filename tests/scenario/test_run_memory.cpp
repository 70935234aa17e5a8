// Peak memory of `ahqp run` (issue 11.8: at most 200 MB RSS for the documented maximum of
// 3600 s): the command line runs in a child process, and the kernel's peak resident set of that
// child (wait4's ru_maxrss, which includes the plotter it starts) is compared for two durations.
// The run keeps at most RunOptions::max_kept_rows (30000) rows in memory and streams the rest, so
// beyond 30 s its memory must not grow with the duration; what remains is the renderer's.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

const std::string kSource = AHQP_SOURCE_DIR;

// A hold with five pushes at the tool, plots and one end snapshot, `duration` seconds long.
fs::path write_scenario(const fs::path& dir, double duration) {
  const fs::path file = dir / ("hold-" + std::to_string(static_cast<int>(duration)) + ".yaml");
  std::ofstream out(file);
  out << "name: memory\nkind: disturbance\nduration: " << duration << "\nseed: 1\n"
      << "robot:\n  model: " << kSource << "/models/panda/panda.xml\n"
      << "plant:\n  scene: " << kSource << "/models/scenes/panda_table.xml\n"
      << "controller:\n  box: {min: [0.2, -0.5, 0.05], max: [0.8, 0.5, 0.9]}\n"
      << "disturbances:\n";
  for (int k = 1; k <= 5; ++k) {
    out << "  - {t: " << k << ".0, duration: 0.15, direction: [1, 0, 0], magnitude: 30.0, "
        << "profile: half_sine}\n";
  }
  out << "outputs:\n  plots: true\n  snapshots:\n    - {name: start, t: 0.0}\n";
  return file;
}

struct ChildRun {
  int exit_code = -1;
  long max_rss_kb = 0;
};

ChildRun run_cli(const fs::path& scenario, const fs::path& out_dir) {
  ChildRun result;
  std::fflush(stdout);  // nothing buffered here may be written again by the child
  const pid_t pid = fork();
  if (pid == 0) {
    // The child's own output goes to a file beside the outputs' folder.
    std::freopen((out_dir.string() + ".txt").c_str(), "w", stdout);
    std::freopen((out_dir.string() + ".txt").c_str(), "a", stderr);
    execl(AHQP_CLI, AHQP_CLI, "run", scenario.c_str(), "--out", out_dir.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (pid > 0 && wait4(pid, &status, 0, &usage) == pid && WIFEXITED(status)) {
    result.exit_code = WEXITSTATUS(status);
    result.max_rss_kb = usage.ru_maxrss;  // kilobytes on Linux
  }
  return result;
}

long count_lines(const fs::path& file) {
  std::ifstream in(file);
  long lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines;
}

TEST(RunMemory, PeakResidentSetIsBoundedAndDoesNotGrowWithTheDuration) {
  const fs::path dir = fs::temp_directory_path() / ("ahqp-run-memory-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  long peak_kb[2] = {0, 0};
  const double durations[2] = {40.0, 120.0};
  for (int i = 0; i < 2; ++i) {
    const fs::path scenario = write_scenario(dir, durations[i]);
    const fs::path out = dir / ("out-" + std::to_string(i));
    const ChildRun run = run_cli(scenario, out);
    // 0, or 5 (the torque saturated or rate limited during a push): the run completed and wrote
    // every output (1, 2, 3 would say otherwise).
    ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 5)
        << "exit " << run.exit_code << ", see " << out.string() << ".txt";
    EXPECT_EQ(count_lines(out / "log.csv"), static_cast<long>(durations[i] * 1000.0) + 1);
    EXPECT_TRUE(fs::exists(out / "snapshot_start.png"));
    peak_kb[i] = run.max_rss_kb;
    std::printf("%.0f s run: peak RSS %.1f MB\n", durations[i], run.max_rss_kb / 1024.0);
  }
  EXPECT_LE(peak_kb[0], 200L * 1024);
  EXPECT_LE(peak_kb[1], 200L * 1024);
  // Three times the duration (40 s: 20 000 rows kept, every second one; 120 s: every fourth):
  // the same memory, to a few MB of allocator noise.
  EXPECT_LE(peak_kb[1] - peak_kb[0], 8L * 1024);
  fs::remove_all(dir);
}

}  // namespace
