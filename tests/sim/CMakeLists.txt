find_package(GTest REQUIRED)
find_package(mujoco REQUIRED)
include(GoogleTest)

# Files the tests read: the repository's models (scenes include the Panda file).
set(_sim_test_definitions AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")

add_executable(test_sim_human test_human_hand.cpp test_force_impulse.cpp test_spring_wall.cpp)
target_link_libraries(test_sim_human PRIVATE ahqp::sim GTest::gtest_main)
gtest_discover_tests(test_sim_human)

add_executable(test_sim_plant test_mujoco_plant.cpp test_scene_files.cpp test_gaz_friction.cpp)
target_link_libraries(test_sim_plant PRIVATE ahqp::sim mujoco::mujoco GTest::gtest_main)
target_compile_definitions(test_sim_plant PRIVATE ${_sim_test_definitions})
gtest_discover_tests(test_sim_plant)

# One test program of its own: it replaces the global operator new to count allocations.
add_executable(test_sim_plant_realtime test_plant_realtime.cpp)
target_link_libraries(test_sim_plant_realtime PRIVATE ahqp::sim mujoco::mujoco GTest::gtest_main)
target_compile_definitions(test_sim_plant_realtime PRIVATE ${_sim_test_definitions})
gtest_discover_tests(test_sim_plant_realtime)

# Closed-loop tests against the controller's own robot model (a separate RobotModel/RobotData).
add_executable(test_sim_plant_control test_plant_control.cpp)
target_link_libraries(test_sim_plant_control PRIVATE ahqp::sim ahqp::robot GTest::gtest_main)
target_compile_definitions(test_sim_plant_control PRIVATE ${_sim_test_definitions})
gtest_discover_tests(test_sim_plant_control)
