// One control period of the plant (write_torque: set the torque, one physics step, refresh the
// kinematics, measure), the Panda held at the ready pose by a joint-impedance law.
#include <ahqp/sim/mujoco_plant.hpp>

#include <benchmark/benchmark.h>

#include <numbers>
#include <string>

namespace {

using ahqp::sim::MujocoPlant;
using ahqp::sim::PlantSettings;

Eigen::VectorXd ready_pose() {
  constexpr double pi = std::numbers::pi;
  Eigen::VectorXd q(7);
  q << 0, -pi / 4, 0, -3 * pi / 4, 0, pi / 2, pi / 4;
  return q;
}

void run_plant(benchmark::State& bench, const char* scene, bool with_point_force) {
  PlantSettings settings;
  settings.scene_file = std::string(AHQP_SOURCE_DIR) + "/models/scenes/" + scene;
  MujocoPlant plant(settings);
  const int tcp = plant.add_point_load("tcp");
  const Eigen::VectorXd q0 = ready_pose();
  Eigen::VectorXd K(7), D(7), tau(7);
  K << 600, 600, 600, 600, 250, 150, 50;
  D << 50, 50, 50, 50, 30, 25, 15;
  ahqp::robot::RobotState state;
  state.resize(7);
  for (auto _ : bench) {
    plant.read_state(state);
    // No gravity term: the arm sags to a steady pose, which is enough to time a step.
    tau = K.cwiseProduct(q0 - state.q) - D.cwiseProduct(state.dq);
    if (with_point_force) plant.set_point_force(tcp, Eigen::Vector3d(0, 0, -10));
    benchmark::DoNotOptimize(plant.write_torque(state.t, tau));
  }
  bench.SetItemsProcessed(bench.iterations());
}

void BM_PlantStepTable(benchmark::State& bench) {
  run_plant(bench, "panda_table.xml", false);
}
void BM_PlantStepTablePointForce(benchmark::State& bench) {
  run_plant(bench, "panda_table.xml", true);
}
void BM_PlantStepBoxFilling(benchmark::State& bench) {
  run_plant(bench, "panda_box_filling.xml", false);
}

BENCHMARK(BM_PlantStepTable);
BENCHMARK(BM_PlantStepTablePointForce);
BENCHMARK(BM_PlantStepBoxFilling);

}  // namespace

BENCHMARK_MAIN();
