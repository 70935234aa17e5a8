// Builds the augmented HQP stack through the API, reaches a target in a closed kinematic loop
// (q ← q_d each tick), then lets a simulated push move the measured joints steadily so that the
// supervisor switches to the free behaviour and back, and prints what happened.
//
//   build/examples/example_reach_and_yield [path/to/panda.xml]   (default: from the repository
//   root)
#include <ahqp/controller/controller.hpp>
#include <ahqp/controller/default_stack.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  const std::string model_file = argc > 1 ? argv[1] : std::string("models/panda/panda.xml");
  try {
    const ahqp::robot::RobotModel model = ahqp::robot::RobotModel::load(model_file);
    ahqp::controller::DefaultStackIds ids;
    ahqp::controller::Controller controller(model,
                                            ahqp::controller::make_default_stack(model, {}, &ids));

    Eigen::VectorXd q = model.home();
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(model.num_joints());
    controller.reset(q, dq);
    auto& target = static_cast<ahqp::tasks::TargetTask&>(controller.stack().task(ids.target));
    Eigen::Isometry3d X_t = controller.data().X_Wd;
    X_t.translation() << 0.5, 0.1, 0.35;
    target.set_target(X_t);

    // 3 s of reaching, then 1.5 s during which the measured joint 1 is held 0.02 rad away from
    // q_d (a steady push the kinematic loop cannot show otherwise), then 3 s more.
    Eigen::VectorXd q_measured = q;
    for (int k = 0; k < 7500; ++k) {
      q_measured = q;
      if (k >= 3000 && k < 4500) q_measured(0) += 0.02;
      const ahqp::controller::TickStatus status = controller.tick(q_measured, dq);
      if (ahqp::controller::is_fault(status)) {
        std::printf("tick %d: %s\n", k, std::string(ahqp::controller::to_string(status)).c_str());
        return 1;
      }
      q = controller.data().q_d;
      dq = controller.data().dq_d;
      if (k % 1500 == 1499) {
        const Eigen::Vector3d p = controller.data().X_Wd.translation();
        std::printf("t = %.1f s  x_d = (%.3f, %.3f, %.3f)  e_q = %.4f rad  %s\n",
                    controller.data().t, p.x(), p.y(), p.z(), controller.data().e_q,
                    std::string(ahqp::controller::to_string(controller.data().behaviour)).c_str());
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
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "example: %s\n", e.what());
    return 1;
  }
}
