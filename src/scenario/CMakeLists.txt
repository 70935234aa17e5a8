find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(NOT TARGET ahqp::controller)
  message(STATUS "ahqp: scenario layer skipped (no controller yet)")
  return()
endif()
ahqp_add_library(scenario
  SOURCES scenario_file.cpp scenario_stack.cpp scenario_runner.cpp scenario_metrics.cpp
          scenario_outputs.cpp scene_setup.cpp
  PUBLIC_DEPS ahqp::controller ahqp::sim ahqp::analysis ahqp::render
  # ahqp_io (the controller configuration reader) is defined after this folder; CMake resolves
  # the name when it generates the build.
  PRIVATE_DEPS ahqp_io yaml-cpp nlohmann_json::nlohmann_json)
