// `ahqp hlsp solve FILE` and `ahqp hlsp bench FILE [--repeat R]`: the solver on hlsp-v1 /
// hlsp-seq-v1 files, with the JSON outputs fixed by DESIGN.md ("Contracts").
#include "command_registry.hpp"

#include <ahqp/io/hlsp_json.hpp>
#include <ahqp/io/hlsp_reference_check.hpp>
#include <ahqp/solver/hlsp_solver.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

using ahqp::io::HlspFileError;
using nlohmann::json;

using ahqp::io::invalid_input_message;

int run_solve(const std::string& path) {
  try {
    const ahqp::io::HlspInstance instance = ahqp::io::read_hlsp_problem(path);
    ahqp::solver::HlspSolver solver(instance.problem.capacity());
    const ahqp::solver::HlspResult& result = solver.solve(instance.problem);
    if (result.status == ahqp::solver::HlspStatus::kInvalidInput) {
      std::fprintf(stderr, "ahqp hlsp solve: %s: %s\n", path.c_str(),
                   invalid_input_message(result, instance.problem).c_str());
      return 1;
    }
    // A solution is reported only when every figure of it is a number.
    bool finite = result.x.allFinite();
    for (int k = 0; k < result.num_levels; ++k) {
      finite = finite && std::isfinite(result.levels[static_cast<std::size_t>(k)].violation);
    }
    if (!finite) {
      std::fprintf(stderr,
                   "ahqp hlsp solve: %s: the solution overflowed (a non-finite x or violation); "
                   "rescale the problem\n",
                   path.c_str());
      return 1;
    }
    json out;
    out["status"] = std::string(ahqp::solver::to_string(result.status));
    out["x"] = std::vector<double>(result.x.data(), result.x.data() + result.x.size());
    std::vector<double> violation;
    json levels = json::array();
    for (int k = 0; k < result.num_levels; ++k) {
      const auto& level = result.levels[static_cast<std::size_t>(k)];
      const double v = ahqp::io::unscaled_violation(instance, k, level.violation);
      violation.push_back(v);
      levels.push_back({{"name", instance.problem.level(k).name()},
                        {"violation", v},
                        {"active_rows", level.active_rows},
                        {"iterations", level.iterations},
                        {"rank", level.rank},
                        {"restarted_cold", level.restarted_cold},
                        {"kept_factorisation", level.kept_factorisation}});
    }
    out["violation"] = violation;
    out["iterations"] = result.iterations;
    out["solve_us"] = result.solve_us;
    out["levels"] = levels;
    std::printf("%s\n", out.dump().c_str());
    return 0;
  } catch (const HlspFileError& e) {
    std::fprintf(stderr, "ahqp hlsp solve: %s\n", e.what());
    return 1;
  }
}

double percentile(std::vector<double> sorted, double q) {
  if (sorted.empty()) return 0.0;
  std::sort(sorted.begin(), sorted.end());
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(position));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (position - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

int run_bench(const std::string& path, int repeat) {
  try {
    const ahqp::io::HlspSequence sequence = ahqp::io::read_hlsp_sequence(path);
    ahqp::solver::HlspSolver solver(sequence.capacity);
    const std::size_t num_ticks = sequence.ticks.size();
    std::vector<double> times;
    times.reserve(num_ticks * static_cast<std::size_t>(repeat));
    std::vector<Eigen::VectorXd> x(num_ticks);
    std::vector<int> failed(num_ticks, 0);
    // One warm-started run through the ticks, `repeat` times over: only the very first tick
    // starts cold (each pass starts from the last tick of the previous one).
    for (int r = 0; r < repeat; ++r) {
      for (std::size_t t = 0; t < num_ticks; ++t) {
        const auto& problem = sequence.ticks[t].problem;
        const auto start = std::chrono::steady_clock::now();
        const ahqp::solver::HlspResult& result = solver.solve(problem);
        const auto stop = std::chrono::steady_clock::now();
        times.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
        if (result.status == ahqp::solver::HlspStatus::kInvalidInput) {
          std::fprintf(stderr, "ahqp hlsp bench: %s: ticks[%zu]: %s\n", path.c_str(), t,
                       invalid_input_message(result, problem).c_str());
          return 1;
        }
        if (result.status != ahqp::solver::HlspStatus::kOptimal) failed[t] = 1;
        if (r == repeat - 1) x[t] = result.x;  // checked after the timing loop
      }
    }
    double max_error = 0.0;
    int failures = 0;
    for (std::size_t t = 0; t < num_ticks; ++t) {
      const auto& tick = sequence.ticks[t];
      const auto comparison =
          ahqp::io::compare_with_reference(tick.problem, tick.level_of, x[t], tick.reference);
      max_error = std::max(max_error, comparison.max_abs_x_error);
      if (failed[t] != 0 || !comparison.violations_match || !comparison.x_matches) ++failures;
    }
    json out;
    out["ticks"] = num_ticks;
    out["repeat"] = repeat;
    out["median_us"] = percentile(times, 0.5);
    out["p99_us"] = percentile(times, 0.99);
    out["max_us"] = times.empty() ? 0.0 : *std::max_element(times.begin(), times.end());
    out["max_abs_x_error"] = max_error;
    out["failures"] = failures;
    std::printf("%s\n", out.dump().c_str());
    return 0;
  } catch (const HlspFileError& e) {
    std::fprintf(stderr, "ahqp hlsp bench: %s\n", e.what());
    return 1;
  }
}

const ahqp::cli::CommandRegistrar kRegistrar([](CLI::App& root, int& exit_code) {
  CLI::App* hlsp = ahqp::cli::subcommand_group(root, "hlsp", "Hierarchical least-squares problems");

  auto file = std::make_shared<std::string>();
  CLI::App* solve = hlsp->add_subcommand("solve", "Solve an hlsp-v1 file and print JSON");
  solve->footer(
      "Exit status: 0 a finite solution was printed; 1 an unreadable or invalid file (bad JSON, "
      "wrong dimensions, NaN, lower > upper, n above the size cap of 2000, a number above 1e150) "
      "or a solution that overflowed.");
  solve->add_option("FILE", *file, "hlsp-v1 problem")->required();
  solve->callback([file, &exit_code] { exit_code = run_solve(*file); });

  auto bench_file = std::make_shared<std::string>();
  auto repeat = std::make_shared<int>(1);
  CLI::App* bench = hlsp->add_subcommand(
      "bench",
      "Solve the ticks of an hlsp-seq-v1 (or hlsp-v1) file in order, warm-started, and "
      "print timing and accuracy as JSON");
  bench->footer(
      "Exit status: 0 the benchmark ran (ticks that disagree with their reference are counted in "
      "'failures'); 1 an unreadable or invalid file.");
  bench->add_option("FILE", *bench_file, "hlsp-seq-v1 sequence or hlsp-v1 problem")->required();
  bench->add_option("--repeat", *repeat, "passes over the ticks")->check(CLI::Range(1, 1000000));
  bench->callback(
      [bench_file, repeat, &exit_code] { exit_code = run_bench(*bench_file, *repeat); });
});

}  // namespace
