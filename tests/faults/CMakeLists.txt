find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(test_faults_robot test_faulty_robot.cpp)
target_link_libraries(test_faults_robot PRIVATE ahqp::faults ahqp::robot GTest::gtest_main)
gtest_discover_tests(test_faults_robot TEST_PREFIX faults.)

# A program of its own: it replaces the global operator new to count allocations.
add_executable(test_faults_realtime test_faults_realtime.cpp)
target_link_libraries(test_faults_realtime PRIVATE ahqp::faults ahqp::robot GTest::gtest_main)
gtest_discover_tests(test_faults_realtime TEST_PREFIX faults.)

# Bounded libFuzzer run of every parser (ASan + UBSan), built with clang in a folder of its own.
# Skipped (exit 77) when clang or libFuzzer is missing. The first run also builds the targets.
add_test(NAME faults.fuzz_bounded_run
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_bounded_run.sh" "${AHQP_SOURCE_DIR}"
          "${CMAKE_BINARY_DIR}/fuzz-clang" 30)
set_tests_properties(faults.fuzz_bounded_run PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1800)

# The soak runner and the documented end state of every fault, against the Panda plant.
add_executable(test_faults_soak test_soak_runner.cpp)
target_link_libraries(test_faults_soak PRIVATE ahqp::faults GTest::gtest_main)
target_compile_definitions(test_faults_soak PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
gtest_discover_tests(test_faults_soak TEST_PREFIX faults. PROPERTIES TIMEOUT 600)

# The stiff-wall check of issue 6 (10^2 … 10^5 N/m).
add_executable(test_faults_wall test_stiff_wall.cpp)
target_link_libraries(test_faults_wall PRIVATE ahqp::faults ahqp::sim GTest::gtest_main)
target_compile_definitions(test_faults_wall PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
gtest_discover_tests(test_faults_wall TEST_PREFIX faults. PROPERTIES TIMEOUT 600)

# FaultyRobot + plant + controller: a non-finite measurement latches on its own tick.
add_executable(test_faults_latch test_fault_latch.cpp)
target_link_libraries(test_faults_latch PRIVATE ahqp::faults ahqp::sim GTest::gtest_main)
target_compile_definitions(test_faults_latch PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
gtest_discover_tests(test_faults_latch TEST_PREFIX faults. PROPERTIES TIMEOUT 600)

# Hard pushes (100–300 N) against the Panda plant: braked to rest within the limits (issue 11).
add_executable(test_faults_push test_large_push.cpp)
target_link_libraries(test_faults_push PRIVATE ahqp::faults ahqp::sim ahqp::analysis
                      GTest::gtest_main)
target_compile_definitions(test_faults_push PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
gtest_discover_tests(test_faults_push TEST_PREFIX faults. PROPERTIES TIMEOUT 600)

# `ahqp soak` refuses bad options with a clear message (no 309-digit range, no wrapped negative
# seed, no silently unwritten episode log).
if(TARGET ahqp_cli)
  function(ahqp_soak_refusal name rc pattern)
    add_test(NAME faults.soak_cli_refuses_${name}
      COMMAND /usr/bin/python3 ${AHQP_SOURCE_DIR}/tests/franka/expect_failure.py --rc ${rc}
              "--expect=${pattern}" -- $<TARGET_FILE:ahqp_cli> soak ${ARGN})
    set_tests_properties(faults.soak_cli_refuses_${name} PROPERTIES TIMEOUT 60)
  endfunction()
  ahqp_soak_refusal(ticks_zero 105 "--ticks: Value 0 not in range 1 to 2000000000" --ticks 0)
  ahqp_soak_refusal(seed_negative 105 "--seed: expected a whole number >= 0, got '-1'"
                    --seed -1 --ticks 100)
  ahqp_soak_refusal(log_episode_beyond 1 "--log-episode 5: the soak runs 2 episode.s., 0 to 1"
                    --ticks 2600 --log-episode 5 --log-file ${CMAKE_CURRENT_BINARY_DIR}/refused.csv)
  ahqp_soak_refusal(log_episode_alone 1 "--log-episode and --log-file go together"
                    --ticks 100 --log-episode 0)
endif()
