# The fault layer. FaultyRobot needs only the robot interface; the episode faults and the soak
# runner drive the controller against the plant and hold every run to the limit checker.
ahqp_add_library(faults
  SOURCES
    fault_kind.cpp
    seeded_random.cpp
    fault_schedule.cpp
    faulty_robot.cpp
    episode_fault.cpp
    soak_stack.cpp
    soak_runner.cpp
  PUBLIC_DEPS Eigen3::Eigen ahqp::controller ahqp::robot
  PRIVATE_DEPS ahqp::sim ahqp::analysis)
