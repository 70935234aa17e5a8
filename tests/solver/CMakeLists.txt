find_package(GTest REQUIRED)
include(GoogleTest)

function(ahqp_solver_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ahqp::solver ahqp::io GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE AHQP_SHARED_DIR="${AHQP_SHARED_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

ahqp_solver_test(test_solver_random)
