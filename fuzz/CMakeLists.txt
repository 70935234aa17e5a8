# libFuzzer targets of the input parsers (configure with CC=clang CXX=clang++ -DAHQP_FUZZ=ON).
# Each target compiles its parser's sources itself, instrumented for coverage and with
# AddressSanitizer (leaks included) and UndefinedBehaviorSanitizer; the rest of the project keeps
# its normal flags. fuzz/run.sh runs them for longer; tests/faults adds a bounded run to CTest.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AHQP_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()

find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)

set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
  -fno-omit-frame-pointer -g -O1)

function(ahqp_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${AHQP_SOURCE_DIR}/include)
  target_compile_options(${name} PRIVATE ${_fuzz_flags})
  target_link_options(${name} PRIVATE ${_fuzz_flags})
  target_link_libraries(${name} PRIVATE Eigen3::Eigen ${ARG_LIBS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
  set_property(GLOBAL APPEND PROPERTY AHQP_FUZZ_TARGETS ${name})
endfunction()

file(GLOB _solver_sources CONFIGURE_DEPENDS "${AHQP_SOURCE_DIR}/src/solver/*.cpp")
ahqp_add_fuzzer(fuzz_hlsp_json
  SOURCES fuzz_hlsp_json.cpp "${AHQP_SOURCE_DIR}/src/io/hlsp_json.cpp" ${_solver_sources}
  LIBS nlohmann_json::nlohmann_json)
target_include_directories(fuzz_hlsp_json PRIVATE "${AHQP_SOURCE_DIR}/src/solver")

ahqp_add_fuzzer(fuzz_limits_yaml
  SOURCES fuzz_limits_yaml.cpp "${AHQP_SOURCE_DIR}/src/robot/limits_file.cpp"
          "${AHQP_SOURCE_DIR}/src/robot/error_text.cpp"
  LIBS yaml-cpp)

# The YAML readers of the controller configuration and of scenarios: only the reader's own source
# is instrumented; the layers it builds on (robot model, tasks, controller, plant) link as built.
if(TARGET ahqp::controller)
  ahqp_add_fuzzer(fuzz_controller_yaml
    SOURCES fuzz_controller_yaml.cpp "${AHQP_SOURCE_DIR}/src/io/controller_config.cpp"
    LIBS ahqp::controller yaml-cpp)
  target_compile_definitions(fuzz_controller_yaml PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
endif()
if(TARGET ahqp::scenario)
  ahqp_add_fuzzer(fuzz_scenario_yaml
    SOURCES fuzz_scenario_yaml.cpp "${AHQP_SOURCE_DIR}/src/scenario/scenario_file.cpp"
    LIBS ahqp::io ahqp::controller ahqp::sim ahqp::analysis ahqp::render yaml-cpp)
  target_compile_definitions(fuzz_scenario_yaml PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
endif()

get_property(_fuzz_targets GLOBAL PROPERTY AHQP_FUZZ_TARGETS)
add_custom_target(fuzzers DEPENDS ${_fuzz_targets})
