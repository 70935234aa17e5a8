// The controller's per-tick model work on the Panda: update (poses, g, H, m) + TCP pose + Jacobian.
#include <ahqp/robot/robot_model.hpp>

#include <benchmark/benchmark.h>

#include <string>

namespace {

using ahqp::robot::RobotData;
using ahqp::robot::RobotModel;

const std::string kPanda = std::string(AHQP_SOURCE_DIR) + "/models/panda/panda.xml";

void BM_PandaModelUpdate(benchmark::State& state) {
  const RobotModel model = RobotModel::load(kPanda);
  RobotData data(model);
  const int n = model.num_joints();
  Eigen::VectorXd q = model.home(), dq = Eigen::VectorXd::Constant(n, 0.2);
  Eigen::MatrixXd J(6, n);
  const int tool = model.tool_frame();
  int tick = 0;
  for (auto _ : state) {
    q(0) = 1e-4 * (tick++ % 1000);  // a moving configuration, as in a control loop
    update(model, data, q, dq);
    const Eigen::Isometry3d X_WT = frame_pose(model, data, tool);
    frame_jacobian(model, data, tool, J);
    benchmark::DoNotOptimize(X_WT);
    benchmark::DoNotOptimize(J.data());
    benchmark::DoNotOptimize(gravity(data).data());
    benchmark::DoNotOptimize(mass_matrix(data).data());
  }
}
BENCHMARK(BM_PandaModelUpdate);

void BM_PandaJacobianOnly(benchmark::State& state) {
  const RobotModel model = RobotModel::load(kPanda);
  RobotData data(model);
  const int n = model.num_joints();
  update(model, data, model.home(), Eigen::VectorXd::Zero(n));
  Eigen::MatrixXd J(6, n);
  for (auto _ : state) {
    frame_jacobian(model, data, model.tool_frame(), J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_PandaJacobianOnly);

}  // namespace

BENCHMARK_MAIN();
