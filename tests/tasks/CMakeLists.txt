find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(test_tasks_rows
  test_so3.cpp
  test_objective_rows.cpp
  test_manipulability.cpp
  test_constraint_rows.cpp
  test_viability.cpp)
target_link_libraries(test_tasks_rows PRIVATE ahqp::tasks GTest::gtest_main)
gtest_discover_tests(test_tasks_rows)

add_executable(test_tasks_chain test_chain_rows.cpp)
target_link_libraries(test_tasks_chain PRIVATE ahqp::tasks GTest::gtest_main)
target_compile_definitions(test_tasks_chain PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
gtest_discover_tests(test_tasks_chain)
