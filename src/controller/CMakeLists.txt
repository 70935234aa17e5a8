ahqp_add_library(controller
  SOURCES stack.cpp tick_status.cpp compliance_supervisor.cpp gravity_estimator.cpp tracking_lag.cpp measurement_filter.cpp joint_impedance.cpp controller.cpp
    default_stack.cpp reach_script.cpp cartesian_stiffness.cpp control_loop.cpp
  PUBLIC_DEPS ahqp::tasks ahqp::solver ahqp::robot)
