if(NOT TARGET ahqp_solver)
  # The controller needs the hierarchical solver (branch `solver`); until it is merged it is skipped.
  message(STATUS "ahqp: controller layer skipped (no solver implementation yet)")
  return()
endif()
ahqp_add_library(controller
  SOURCES stack.cpp tick_status.cpp compliance_supervisor.cpp joint_impedance.cpp controller.cpp
  PUBLIC_DEPS ahqp::tasks ahqp::solver ahqp::robot)
