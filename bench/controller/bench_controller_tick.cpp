// The whole controller tick (model update, assembly, solve, integration, supervisor, impedance)
// on the shipped Panda stack along the panda-reach script, augmented against classical layout.
#include <ahqp/controller/reach_script.hpp>
#include <ahqp/robot/robot_model.hpp>

#include <benchmark/benchmark.h>

#include <string>

namespace {

void controller_tick(benchmark::State& state, ahqp::tasks::Layout layout) {
  const ahqp::robot::RobotModel model =
      ahqp::robot::RobotModel::load(std::string(AHQP_SOURCE_DIR) + "/models/panda/panda.xml");
  ahqp::controller::ReachScript script(model, layout);
  for (auto _ : state) {
    benchmark::DoNotOptimize(script.step());
  }
  state.counters["active_inequality_ticks"] =
      static_cast<double>(script.controller().data().active_inequality_ticks);
}

BENCHMARK_CAPTURE(controller_tick, augmented, ahqp::tasks::Layout::kAugmented)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(controller_tick, classical, ahqp::tasks::Layout::kClassical)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
