find_package(nlohmann_json 3 REQUIRED)
ahqp_add_library(io
  SOURCES
    hlsp_json.cpp
    hlsp_reference_check.cpp
  PUBLIC_DEPS ahqp::solver
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
