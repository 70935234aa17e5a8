// Builds the augmented HQP stack through the API and runs it against the MuJoCo plant (the Panda
// on its table, torque-driven at 1 kHz): the robot reaches a target; then a person pulls the tool
// with 20 N along +z for 2 s, the supervisor switches to the free behaviour and x_d yields; after
// the release the robot settles at the new equilibrium. Prints what happened.
//
//   build/examples/example_reach_and_yield [repository root]   (default: the current directory)
#include <ahqp/controller/controller.hpp>
#include <ahqp/controller/default_stack.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/sim/mujoco_plant.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : ".";
  try {
    // The controller's own model, and a separate simulated robot.
    const ahqp::robot::RobotModel model =
        ahqp::robot::RobotModel::load(root + "/models/panda/panda.xml");
    ahqp::sim::PlantSettings plant_settings;
    plant_settings.scene_file = root + "/models/scenes/panda_table.xml";
    ahqp::sim::MujocoPlant plant(plant_settings);
    plant.reset(model.home(), Eigen::VectorXd::Zero(model.num_joints()));
    const int hand = plant.add_point_load("tcp");

    // The default stack (DESIGN.md): hard limits, CLIK, target (+ yield), posture, regularisation.
    ahqp::controller::DefaultStackIds ids;
    ahqp::controller::Controller controller(model,
                                            ahqp::controller::make_default_stack(model, {}, &ids));
    ahqp::robot::RobotState state;
    state.resize(model.num_joints());
    plant.read_state(state);
    controller.reset(state.q, state.dq);
    auto& target = static_cast<ahqp::tasks::TargetTask&>(controller.stack().task(ids.target));
    Eigen::Isometry3d X_t = controller.data().X_Wd;
    X_t.translation() << 0.5, 0.1, 0.35;
    target.set_target(X_t);

    const double pull_start = 3.0, pull_end = 5.0;
    for (int k = 0; k < 8000; ++k) {
      const double t = k * 1e-3;
      const bool pulling = t >= pull_start && t < pull_end;
      plant.set_point_force(hand, pulling ? Eigen::Vector3d(0, 0, 20.0) : Eigen::Vector3d::Zero());
      plant.read_state(state);
      const ahqp::controller::TickStatus status = controller.tick(state.q, state.dq);
      if (ahqp::controller::is_fault(status)) {
        std::printf("t = %.3f s: %s\n", t,
                    std::string(ahqp::controller::to_string(status)).c_str());
        return 1;
      }
      plant.write_torque(t, controller.data().tau);
      if (k % 1000 == 999) {
        const ahqp::controller::ControllerData& d = controller.data();
        const Eigen::Vector3d p_d = d.X_Wd.translation();
        const Eigen::Vector3d p_a = d.context.X_Wa.translation();
        std::printf("t = %.1f s  x_d = (%.3f, %.3f, %.3f)  x_a z = %.3f  e_q = %.4f rad  %-11s%s\n",
                    t + 1e-3, p_d.x(), p_d.y(), p_d.z(), p_a.z(), d.e_q,
                    std::string(ahqp::controller::to_string(d.behaviour)).c_str(),
                    pulling ? "  (pulled up with 20 N)" : "");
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
