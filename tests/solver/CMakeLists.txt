find_package(GTest REQUIRED)
include(GoogleTest)

function(ahqp_solver_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ahqp::solver ahqp::io GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE AHQP_SHARED_DIR="${AHQP_SHARED_DIR}"
                                             AHQP_SOLVER_BENCH_DIR="${PROJECT_SOURCE_DIR}/bench/solver")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

ahqp_solver_test(test_solver_random)
ahqp_solver_test(test_solver_closed_form)
ahqp_solver_test(test_solver_kkt_certificate)
ahqp_solver_test(test_solver_realtime)
ahqp_solver_test(test_solver_shipped)
ahqp_solver_test(test_solver_invalid_input)
ahqp_solver_test(test_solver_anti_cycling)
ahqp_solver_test(test_solver_resumed)
ahqp_solver_test(test_solver_kept_factorisation)
ahqp_solver_test(test_solver_fixed_rank)

# The humanoid benchmark's references: certified again by bench/solver/humanoid/certify.py (numpy,
# scipy), which also checks that perturbed answers are rejected.
add_test(NAME solver_humanoid_references_certified
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/solver/humanoid/certify.py
                 ${PROJECT_SOURCE_DIR}/bench/solver/humanoid/humanoid-crouch-reach.json)
