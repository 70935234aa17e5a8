#include <ahqp/controller/default_stack.hpp>
#include <ahqp/io/controller_config.hpp>
#include <ahqp/scenario/scenario_stack.hpp>
#include <ahqp/tasks/posture_task.hpp>
#include <ahqp/tasks/target_task.hpp>
#include <ahqp/tasks/yield_task.hpp>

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
    io::ControllerConfig config = io::controller_from_section(scenario.controller, model);
    made.stack = std::move(config.stack);
    made.settings = std::move(config.settings);
  }
  made.settings.dt = dt;
  controller::Stack& stack = *made.stack;
  for (int id = 0; id < stack.num_tasks(); ++id) {
    if (auto* target = stack.task(id).as_target()) {
      target->reset_target(X_Wt);
    } else if (auto* posture = stack.task(id).as_posture()) {
      if (posture->reference().size() == q_ref.size()) posture->set_reference(q_ref);
    } else if (auto* yield = stack.task(id).as_yield()) {
      if (scenario.controller_config.empty()) yield->set_settings(scenario.controller.yield);
    }
  }
  return made;
}

}  // namespace ahqp::scenario
