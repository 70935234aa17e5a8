#include <ahqp/scenario/scenario_stack.hpp>
#include <ahqp/tasks/cartesian_limits_constraint.hpp>
#include <ahqp/tasks/clik_task.hpp>
#include <ahqp/tasks/joint_limits_constraint.hpp>
#include <ahqp/tasks/posture_task.hpp>
#include <ahqp/tasks/regularisation_task.hpp>
#include <ahqp/tasks/target_task.hpp>
#include <ahqp/tasks/torque_limits_constraint.hpp>
#include <ahqp/tasks/yield_task.hpp>

#include <memory>

namespace ahqp::scenario {

controller::Stack make_scenario_stack(const ControllerSection& section,
                                      const robot::RobotModel& model, const Eigen::VectorXd& q_ref,
                                      const Eigen::Isometry3d& X_Wt) {
  tasks::VariableLayout layout;
  layout.layout = tasks::Layout::kAugmented;
  layout.n = model.num_joints();
  layout.m = section.m;
  controller::Stack stack(layout, section.fade_time);
  const int hard = stack.add_level("hard");
  const int clik = stack.add_level("clik");
  const int target = stack.add_level("target");
  const int posture = stack.add_level("posture");
  const int regularisation = stack.add_level("regularisation");

  tasks::JointLimitsSettings joint_limits;
  joint_limits.scale = section.joint_limits_scale;
  stack.add_task(std::make_shared<tasks::JointLimitsConstraint>(joint_limits), hard);
  stack.add_task(std::make_shared<tasks::CartesianLimitsConstraint>(section.cartesian), hard);
  if (section.torque_limits_scale > 0.0) {
    stack.add_task(std::make_shared<tasks::TorqueLimitsConstraint>(section.torque_limits_scale),
                   hard);
  }
  stack.add_task(std::make_shared<tasks::ClikTask>(tasks::Vector6d::Constant(section.clik_gain)),
                 clik);
  auto target_task = std::make_shared<tasks::TargetTask>(X_Wt, section.target);
  target_task->reset_target(X_Wt);
  stack.add_task(target_task, target);
  if (section.yield_gain > 0.0) {
    stack.add_task(std::make_shared<tasks::YieldTask>(section.yield_gain), target, false);
  }
  if (section.posture_gain > 0.0) {
    stack.add_task(std::make_shared<tasks::PostureTask>(q_ref, section.posture_gain), posture);
  }
  stack.add_task(std::make_shared<tasks::RegularisationTask>(section.regularisation),
                 regularisation);
  return stack;
}

controller::ControllerSettings make_controller_settings(const ControllerSection& section,
                                                        double dt) {
  controller::ControllerSettings settings;
  settings.dt = dt;
  settings.K_qp = section.K_qp;
  settings.K_qd = section.K_qd;
  settings.supervisor = section.supervisor;
  return settings;
}

}  // namespace ahqp::scenario
