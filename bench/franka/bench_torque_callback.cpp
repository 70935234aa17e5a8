// The libfranka callback's time budget (issue 14 item 5): libfranka leaves user code about 300 µs
// of each 1 ms cycle. One run of 10^5 consecutive callbacks (100 s of the lift scenario's
// controller: the reach, the person's lift with its switches, then holding) against the MuJoCo
// plant; each call timed alone (the plant's step is not counted). Reports the median, p99, p99.9
// and the worst call in µs, by the wall clock and by the thread's CPU time (the first call, which
// re-anchors the controller, excluded from the CPU figures).
#include "../../tests/franka/callback_rig.hpp"

#include <benchmark/benchmark.h>
#include <ahqp/sim/human_hand.hpp>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

namespace {

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

// Median, p99, p99.9, max of `values` as counters named PREFIX_…
void report(benchmark::State& state, const std::string& prefix, std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const auto at = [&](double f) {
    return values[static_cast<std::size_t>(f * static_cast<double>(values.size() - 1))];
  };
  state.counters[prefix + "median_us"] = at(0.5);
  state.counters[prefix + "p99_us"] = at(0.99);
  state.counters[prefix + "p99.9_us"] = at(0.999);
  state.counters[prefix + "max_us"] = values.back();
}

void BM_TorqueCallbackWorstCase(benchmark::State& bench_state) {
  constexpr long kTicks = 100000;
  for (auto _ : bench_state) {
    // With libfranka's default 100 Hz low-pass, as `ahqp run --robot` runs by default.
    ahqp::franka::testing_support::Rig rig(static_cast<double>(kTicks) * 1e-3 + 1.0,
                                           ahqp::franka::kDefaultTorqueCutoffHz);
    ahqp::sim::HumanHand hand(*rig.scenario.human);
    const int tool = rig.plant->add_point_load(rig.scenario.tool_point);
    std::vector<double> us(static_cast<std::size_t>(kTicks)), cpu(us.size());
    long finished = 0;
    for (long k = 0; k < kTicks; ++k) {
      rig.measure();
      const double cpu_start = thread_cpu_us();
      const auto start = std::chrono::steady_clock::now();
      const ::franka::Torques out = (*rig.callback)(rig.state, ::franka::Duration(k == 0 ? 0 : 1));
      const auto stop = std::chrono::steady_clock::now();
      cpu[static_cast<std::size_t>(k)] = thread_cpu_us() - cpu_start;
      us[static_cast<std::size_t>(k)] =
          std::chrono::duration<double, std::micro>(stop - start).count();
      finished += out.motion_finished ? 1 : 0;
      const double t = static_cast<double>(k) * 1e-3;
      rig.plant->set_point_force(
          tool, hand.force(t, rig.plant->point_position(tool), rig.plant->point_velocity(tool)));
      rig.apply(out);
    }
    // Wall clock (what the 1 ms cycle sees, preemption included) and the thread's CPU time (the
    // callback's own work).
    report(bench_state, "", us);
    report(bench_state, "cpu_", std::vector<double>(cpu.begin() + 1, cpu.end()));
    bench_state.counters["first_us"] = us.front();
    bench_state.counters["max_after_first_us"] = *std::max_element(us.begin() + 1, us.end());
    bench_state.counters["over_300us"] = static_cast<double>(
        std::count_if(us.begin(), us.end(), [](double v) { return v > 300.0; }));
    bench_state.counters["switches"] = static_cast<double>(rig.result.switches.size());
    bench_state.counters["stopped"] = rig.callback->failure().empty() && finished == 0 ? 0.0 : 1.0;
  }
}
BENCHMARK(BM_TorqueCallbackWorstCase)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
