set(_task_sources
  tick_context.cpp
  so3.cpp
  velocity_interval.cpp
  clik_task.cpp
  target_task.cpp
  posture_task.cpp
  regularisation_task.cpp
  joint_displacement_task.cpp
  cartesian_motion_reduction_task.cpp
  manipulability_task.cpp
  obstacle_distance_task.cpp
  joint_limits_constraint.cpp
  cartesian_limits_constraint.cpp
  torque_limits_constraint.cpp
  cartesian_half_space_constraint.cpp
  yield_task.cpp)
set(_task_deps Eigen3::Eigen)
# The rows that read other frames need the robot model's implementation (branch `model`); until it
# is merged the rest of the layer builds on its own.
if(TARGET ahqp_robot)
  list(APPEND _task_sources kinematic_loop_constraint.cpp chain_half_space_constraint.cpp)
  list(APPEND _task_deps ahqp::robot)
endif()
if(TARGET ahqp_solver)
  list(APPEND _task_deps ahqp::solver)
endif()
ahqp_add_library(tasks SOURCES ${_task_sources} PUBLIC_DEPS ${_task_deps})
