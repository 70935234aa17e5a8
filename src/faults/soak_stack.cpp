#include <ahqp/controller/default_stack.hpp>
#include <ahqp/faults/soak_stack.hpp>
#include <ahqp/tasks/cartesian_half_space_constraint.hpp>
#include <ahqp/tasks/posture_task.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <memory>

namespace ahqp::faults {

controller::Stack make_soak_stack(const robot::RobotModel& model, const Eigen::VectorXd& q_ref,
                                  const Eigen::Isometry3d& X_Wt,
                                  const SoakStackSettings& settings) {
  // The shipped default stack (controller::make_default_stack) with the soak's values, plus one
  // level of user constraints.
  controller::DefaultStackOptions options;
  options.fade_time = settings.fade_time;
  options.K_p = tasks::Vector6d::Constant(settings.clik_gain);
  options.posture_gain = settings.posture_gain;
  options.yield_gain = settings.yield_gain;
  options.rho = settings.regularisation;
  options.joint_limits = settings.joint_limits;
  options.cartesian_limits = settings.cartesian;
  // Placeholders: a test moves them so that they contradict (x ≥ a with a > b, x ≤ b).
  std::vector<tasks::HalfSpace> planes(2);
  planes[0].normal = Eigen::Vector3d::UnitX();
  planes[0].offset = 1e3;
  planes[1].normal = -Eigen::Vector3d::UnitX();
  planes[1].offset = 1e3;
  controller::ExtraLevel user;
  user.name = "user";
  user.tasks.push_back(
      {std::make_shared<tasks::CartesianHalfSpaceConstraint>(planes, 6.5, kUserPlanesName), false});
  options.extra_levels.push_back(std::move(user));
  controller::DefaultStackIds ids;
  controller::Stack stack = controller::make_default_stack(model, options, &ids);

  stack.target_task(ids.target).reset_target(X_Wt);
  stack.posture_task(ids.posture).set_reference(q_ref);
  if (!settings.hard_limits) {
    // A deliberately broken controller (tests): no limit rows at all (they fade out over the
    // first fade_time of the run).
    stack.remove(ids.joint_limits);
    stack.remove(ids.cartesian_limits);
    stack.remove(ids.torque_limits);
  }
  return stack;
}

}  // namespace ahqp::faults
