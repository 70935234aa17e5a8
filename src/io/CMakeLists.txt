find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
ahqp_add_library(io
  SOURCES
    hlsp_json.cpp
    hlsp_reference_check.cpp
    controller_config.cpp
  PUBLIC_DEPS ahqp::solver ahqp::controller
  PRIVATE_DEPS nlohmann_json::nlohmann_json yaml-cpp)
