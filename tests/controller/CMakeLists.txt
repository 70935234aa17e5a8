find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(test_controller_kinematic
  test_stack.cpp
  test_joint_impedance.cpp
  test_compliance_supervisor.cpp
  test_tracking_lag.cpp
  test_measurement_filter.cpp
  test_closed_loop.cpp
  test_cartesian_stiffness.cpp
  test_payload_ramp.cpp
  test_braking.cpp)
target_link_libraries(test_controller_kinematic PRIVATE ahqp::controller ahqp::analysis
                      GTest::gtest_main)
target_compile_definitions(test_controller_kinematic PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
gtest_discover_tests(test_controller_kinematic)

# Its own executable: it replaces the global operator new to count allocations.
add_executable(test_controller_realtime test_realtime.cpp)
target_link_libraries(test_controller_realtime PRIVATE ahqp::controller GTest::gtest_main)
target_compile_definitions(test_controller_realtime PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
gtest_discover_tests(test_controller_realtime)

add_executable(test_controller_config test_controller_config.cpp)
target_link_libraries(test_controller_config PRIVATE ahqp::io ahqp::controller GTest::gtest_main)
target_compile_definitions(test_controller_config PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
gtest_discover_tests(test_controller_config)

# Issue 13.3: every task type from YAML against the same task in code; the checked task queries.
add_executable(test_controller_task_types test_task_types.cpp)
target_link_libraries(test_controller_task_types PRIVATE ahqp::io ahqp::controller GTest::gtest_main)
target_compile_definitions(test_controller_task_types PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
gtest_discover_tests(test_controller_task_types)

# The example program is built with the project and run as a test, on both robot folders.
if(TARGET example_reach_and_yield)
  add_test(NAME example_reach_and_yield
           COMMAND example_reach_and_yield ${AHQP_SOURCE_DIR}/models/panda)
  add_test(NAME example_reach_and_yield_iiwa14
           COMMAND example_reach_and_yield ${AHQP_SOURCE_DIR}/models/iiwa14)
endif()

# The supervisor's defaults against the physics plant.
add_executable(test_controller_plant test_supervisor_plant.cpp)
target_link_libraries(test_controller_plant PRIVATE ahqp::controller ahqp::sim GTest::gtest_main)
target_compile_definitions(test_controller_plant PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
gtest_discover_tests(test_controller_plant)

# Issue 12.4: the gravity-error estimate (own executable: it counts allocations).
add_executable(test_gravity_estimator test_gravity_estimator.cpp)
target_link_libraries(test_gravity_estimator PRIVATE ahqp::controller GTest::gtest_main)
target_compile_definitions(test_gravity_estimator PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
gtest_discover_tests(test_gravity_estimator)
