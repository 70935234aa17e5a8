#include <ahqp/controller/default_stack.hpp>
#include <ahqp/tasks/clik_task.hpp>
#include <ahqp/tasks/posture_task.hpp>
#include <ahqp/tasks/regularisation_task.hpp>
#include <ahqp/tasks/torque_limits_constraint.hpp>
#include <ahqp/tasks/yield_task.hpp>

#include <memory>
#include <stdexcept>

namespace ahqp::controller {

tasks::CartesianLimits default_cartesian_limits(const robot::RobotModel& model) {
  tasks::CartesianLimits limits;
  if (const auto& box = model.description().workspace) {
    limits.p_min = box->min;
    limits.p_max = box->max;
    if (box->xddot_max.size() == 6) limits.xddot_max = box->xddot_max;
  }
  return limits;
}

Stack make_default_stack(const robot::RobotModel& model, const DefaultStackOptions& options,
                         DefaultStackIds* ids) {
  const tasks::VariableLayout layout{options.layout, model.num_joints(), options.m};
  Stack stack(layout, options.fade_time);
  const int hard = stack.add_level("hard");
  // The torque rows (19) sit in their own level right below the kinematic limits: the joint and
  // x_d limits are never traded against them, and they hold whenever the kinematic limits leave
  // a torque-feasible motion (docs/notation.md, "torque rows").
  const int torque = options.torque_limits ? stack.add_level("torque") : -1;
  std::vector<int> extra_levels;
  for (const ExtraLevel& level : options.extra_levels) {
    extra_levels.push_back(stack.add_level(level.name));
    if (extra_levels.back() < 0) {
      throw std::invalid_argument("default stack: the extra level name '" + level.name +
                                  "' is already used");
    }
  }
  const int clik = stack.add_level("clik");
  const int target = stack.add_level("target");
  const int posture = stack.add_level("posture");
  const int regularisation = stack.add_level("regularisation");

  robot::RobotData data(model);
  robot::update(model, data, model.home(), Eigen::VectorXd::Zero(model.num_joints()));
  const Eigen::Isometry3d X_W_home = robot::frame_pose(model, data, model.tool_frame());

  DefaultStackIds made;
  made.joint_limits =
      stack.add_task(std::make_shared<tasks::JointLimitsConstraint>(options.joint_limits), hard);
  if (layout.augmented()) {
    made.cartesian_limits =
        stack.add_task(std::make_shared<tasks::CartesianLimitsConstraint>(
                           options.cartesian_limits.value_or(default_cartesian_limits(model))),
                       hard);
  }
  if (options.torque_limits) {
    made.torque_limits = stack.add_task(
        std::make_shared<tasks::TorqueLimitsConstraint>(options.torque_scale), torque);
  }
  for (std::size_t k = 0; k < options.extra_levels.size(); ++k) {
    for (const ExtraLevel::Entry& entry : options.extra_levels[k].tasks) {
      made.extra.push_back(stack.add_task(entry.task, extra_levels[k], entry.active));
      if (made.extra.back() < 0) {
        throw std::invalid_argument("default stack: an extra task is empty or its name is used");
      }
    }
  }
  made.clik = stack.add_task(std::make_shared<tasks::ClikTask>(options.K_p), clik);
  if (layout.augmented()) {
    made.target =
        stack.add_task(std::make_shared<tasks::TargetTask>(X_W_home, options.target), target);
    made.yield = stack.add_task(std::make_shared<tasks::YieldTask>(options.yield_gain), target,
                                /*active=*/false);
  }
  made.posture = stack.add_task(
      std::make_shared<tasks::PostureTask>(model.home(), options.posture_gain), posture);
  made.regularisation =
      stack.add_task(std::make_shared<tasks::RegularisationTask>(options.rho), regularisation);
  if (ids != nullptr) *ids = made;
  return stack;
}

}  // namespace ahqp::controller
