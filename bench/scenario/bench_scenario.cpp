// Whole scenario runs (plant step, controller tick, person's force, logging) per shipped scenario:
// the realtime factor (simulated time / wall time) that metrics.json reports, measured here.
// The issue asks for at least 20 on the project's 2-core machine.
#include <ahqp/scenario/scenario_file.hpp>
#include <ahqp/scenario/scenario_runner.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

namespace {

void run(benchmark::State& state, const std::string& name) {
  const ahqp::scenario::Scenario scenario = ahqp::scenario::load_scenario(
      std::filesystem::path(AHQP_SOURCE_DIR) / "scenarios" / (name + ".yaml"));
  double simulated = 0.0, wall = 0.0;
  for (auto _ : state) {
    const ahqp::scenario::RunResult result = ahqp::scenario::run_scenario(scenario);
    simulated += static_cast<double>(result.log.samples.size()) * 1e-3;
    wall += result.wall_time_s;
    benchmark::DoNotOptimize(result.log.samples.data());
  }
  state.counters["realtime_factor"] = wall > 0.0 ? simulated / wall : 0.0;
}

void BM_Lift(benchmark::State& state) {
  run(state, "lift");
}
void BM_Disturbance(benchmark::State& state) {
  run(state, "disturbance");
}
void BM_BoxFilling(benchmark::State& state) {
  run(state, "box-filling");
}

BENCHMARK(BM_Lift)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Disturbance)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_BoxFilling)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
