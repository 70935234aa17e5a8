#include <ahqp/controller/default_stack.hpp>
#include <ahqp/io/controller_config.hpp>
#include <ahqp/scenario/scenario_stack.hpp>
#include <ahqp/tasks/posture_task.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <stdexcept>

namespace ahqp::scenario {

ScenarioController make_scenario_controller(const Scenario& scenario,
                                            const robot::RobotModel& model,
                                            const Eigen::VectorXd& q_ref,
                                            const Eigen::Isometry3d& X_Wt, double dt) {
  ScenarioController made;
  if (!scenario.controller_config.empty()) {
    io::ControllerConfig config = io::load_controller_config(scenario.controller_config, model);
    made.stack = std::move(config.stack);
    made.settings = std::move(config.settings);
  } else {
    const ControllerSection& section = scenario.controller;
    controller::DefaultStackOptions options;
    options.m = section.m;
    options.fade_time = section.fade_time;
    options.K_p = tasks::Vector6d::Constant(section.clik_gain);
    options.target = section.target;
    options.posture_gain = section.posture_gain;
    options.yield_gain = section.yield_gain;
    options.rho = section.regularisation;
    options.joint_limits.scale = section.joint_limits_scale;
    options.cartesian_limits = section.cartesian;
    options.torque_limits = section.torque_limits_scale > 0.0;
    options.torque_scale = section.torque_limits_scale > 0.0 ? section.torque_limits_scale : 1.0;
    made.stack =
        std::make_unique<controller::Stack>(controller::make_default_stack(model, options));
    made.settings.K_qp = section.K_qp;
    made.settings.K_qd = section.K_qd;
    made.settings.supervisor = section.supervisor;
    made.settings.gravity_estimate = section.gravity_estimate;
    made.settings.measurement_filter_time = section.measurement_filter_time;
  }
  made.settings.dt = dt;
  controller::Stack& stack = *made.stack;
  for (int id = 0; id < stack.num_tasks(); ++id) {
    if (auto* target = dynamic_cast<tasks::TargetTask*>(&stack.task(id))) {
      target->reset_target(X_Wt);
    } else if (auto* posture = dynamic_cast<tasks::PostureTask*>(&stack.task(id))) {
      if (posture->reference().size() == q_ref.size()) posture->set_reference(q_ref);
    }
  }
  return made;
}

}  // namespace ahqp::scenario
