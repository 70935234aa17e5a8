find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(GoogleTest)
if(NOT TARGET ahqp::scenario)
  return()
endif()

set(_scenario_test_definitions AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}"
    AHQP_SCENARIO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

add_executable(test_scenario_file test_scenario_file.cpp)
target_link_libraries(test_scenario_file PRIVATE ahqp::scenario GTest::gtest_main)
target_compile_definitions(test_scenario_file PRIVATE ${_scenario_test_definitions})
gtest_discover_tests(test_scenario_file)

add_executable(test_scenario_run test_scenario_run.cpp)
target_link_libraries(test_scenario_run PRIVATE ahqp::scenario nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(test_scenario_run PRIVATE ${_scenario_test_definitions})
gtest_discover_tests(test_scenario_run PROPERTIES TIMEOUT 300)

# The command line: `ahqp check` passes an unedited log and flags one edited to break a limit.
if(TARGET ahqp_cli)
  add_test(NAME scenario_cli_check
           COMMAND ${CMAKE_COMMAND} -DAHQP=$<TARGET_FILE:ahqp_cli>
                   -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/short_push.yaml
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_check
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.cmake)
  set_tests_properties(scenario_cli_check PROPERTIES TIMEOUT 300)

  # The shipped scenarios at full length against the issue's thresholds (label `scenario`).
  foreach(name lift disturbance reach-box reach-interrupted box-filling)
    if(EXISTS "${AHQP_SOURCE_DIR}/scenarios/${name}.yaml")
      add_test(NAME scenario_full_${name}
               COMMAND ${CMAKE_COMMAND} -DAHQP=$<TARGET_FILE:ahqp_cli> -DNAME=${name}
                       -DSCENARIO=${AHQP_SOURCE_DIR}/scenarios/${name}.yaml
                       -DWORK=${CMAKE_CURRENT_BINARY_DIR}/full_${name}
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/check_thresholds.cmake)
      set_tests_properties(scenario_full_${name} PROPERTIES LABELS scenario TIMEOUT 600)
    endif()
  endforeach()
endif()
