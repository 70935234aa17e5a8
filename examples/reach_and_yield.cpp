// Builds the augmented HQP stack through the API and runs it against the MuJoCo plant (the robot
// folder's arm in its default scene, torque-driven at 1 kHz) through the control loop
// (controller::ControlLoop: read → tick → write): the robot reaches a target; then a person pulls
// the tool with 20 N along +z for 2 s, the supervisor switches to the free behaviour and x_d
// yields; after the release the robot settles at the new equilibrium. Prints what happened.
//
//   build/examples/example_reach_and_yield [robot folder]   (default: models/panda)
#include <ahqp/controller/control_loop.hpp>
#include <ahqp/controller/controller.hpp>
#include <ahqp/controller/default_stack.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/sim/mujoco_plant.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

namespace {

constexpr double kPullStart = 3.0, kPullEnd = 5.0;  // s

// The person (a force at the tool point over each coming period) and the printout.
class Scene final : public ahqp::controller::StepObserver {
 public:
  Scene(ahqp::sim::MujocoPlant& plant, int tool) : plant_(plant), tool_(tool) {}
  void on_command(const ahqp::controller::StepRecord& r) override {
    const bool pulling = pulling_at(r.index);
    plant_.set_point_force(tool_, pulling ? Eigen::Vector3d(0, 0, 20.0) : Eigen::Vector3d::Zero());
  }
  void on_step(const ahqp::controller::StepRecord& r) override {
    if (r.index % 1000 != 999 || r.data == nullptr) return;
    const ahqp::controller::ControllerData& d = *r.data;
    const Eigen::Vector3d p_d = d.X_Wd.translation();
    const Eigen::Vector3d p_a = d.context.X_Wa.translation();
    std::printf("t = %.1f s  x_d = (%.3f, %.3f, %.3f)  x_a z = %.3f  e_q = %.4f rad  %-11s%s\n",
                static_cast<double>(r.index + 1) * 1e-3, p_d.x(), p_d.y(), p_d.z(), p_a.z(), d.e_q,
                std::string(ahqp::controller::to_string(d.behaviour)).c_str(),
                pulling_at(r.index) ? "  (pulled up with 20 N)" : "");
  }

 private:
  static bool pulling_at(long k) {
    const double t = static_cast<double>(k) * 1e-3;
    return t >= kPullStart && t < kPullEnd;
  }
  ahqp::sim::MujocoPlant& plant_;
  int tool_;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string folder = argc > 1 ? argv[1] : "models/panda";
  try {
    // The controller's own model, and a separate simulated robot in the folder's scene.
    const ahqp::robot::RobotModel model = ahqp::robot::RobotModel::load(folder);
    ahqp::sim::PlantSettings plant_settings;
    ahqp::sim::use_robot(plant_settings, model);
    ahqp::sim::MujocoPlant plant(plant_settings);
    plant.reset(model.home(), Eigen::VectorXd::Zero(model.num_joints()));
    const int tool = plant.add_point_load(model.frame_name(model.tool_frame()));

    // The default stack (DESIGN.md): hard limits, CLIK, target (+ yield), posture, regularisation.
    ahqp::controller::DefaultStackIds ids;
    ahqp::controller::Controller controller(model,
                                            ahqp::controller::make_default_stack(model, {}, &ids));
    Scene scene(plant, tool);
    ahqp::controller::ControlLoop loop(controller, plant, &scene);
    if (const auto status = loop.reset(); status != ahqp::controller::StepStatus::kOk) {
      std::fprintf(stderr, "example: first reading: %s\n",
                   std::string(ahqp::controller::to_string(status)).c_str());
      return 1;
    }
    // A target 0.2 m forward, 0.1 m to the left and 0.14 m below the home tool pose.
    ahqp::tasks::TargetTask& target = controller.stack().target_task(ids.target);
    Eigen::Isometry3d X_t = controller.data().X_Wd;
    X_t.translation() += Eigen::Vector3d(0.2, 0.1, -0.14);
    target.set_target(X_t);

    // 8 s of steps; any status but ok ends the example (a safe state is a failure here).
    for (int k = 0; k < 8000; ++k) {
      const ahqp::controller::StepStatus status = loop.step();
      if (status != ahqp::controller::StepStatus::kOk) {
        std::printf("t = %.3f s: %s (%s)\n", k * 1e-3,
                    std::string(ahqp::controller::to_string(status)).c_str(),
                    std::string(ahqp::controller::to_string(controller.data().status)).c_str());
        return 1;
      }
    }
    const ahqp::controller::ComplianceSupervisor& supervisor = controller.supervisor();
    for (int k = 0; k < std::min(supervisor.num_events(), supervisor.max_events()); ++k) {
      std::printf("switch at t = %.3f s to %s (e_q = %.4f rad)\n", supervisor.event(k).t,
                  std::string(ahqp::controller::to_string(supervisor.event(k).to)).c_str(),
                  supervisor.event(k).e_q);
    }
    std::printf("ticks %ld, torque saturated %ld, rate limited %ld\n", controller.data().ticks,
                controller.data().tau_saturated_ticks, controller.data().rate_limited_ticks);
    return supervisor.num_events() >= 1 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "example: %s\n", e.what());
    return 1;
  }
}
