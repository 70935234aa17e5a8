find_package(GTest REQUIRED)
find_package(mujoco REQUIRED)
include(GoogleTest)

# One executable per concept; they read models/panda/ from the source tree.
foreach(name kinematics dynamics)
  add_executable(test_robot_${name} test_robot_${name}.cpp)
  target_link_libraries(test_robot_${name} PRIVATE ahqp::robot GTest::gtest_main)
  target_compile_definitions(test_robot_${name} PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
  gtest_discover_tests(test_robot_${name} TEST_PREFIX robot.)
endforeach()
# The inverse-dynamics check steps MuJoCo's own forward dynamics.
target_link_libraries(test_robot_dynamics PRIVATE mujoco::mujoco)
