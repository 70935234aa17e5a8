find_package(benchmark REQUIRED)

add_executable(bench_robot_model bench_robot_model.cpp)
target_link_libraries(bench_robot_model PRIVATE ahqp::robot benchmark::benchmark)
target_compile_definitions(bench_robot_model PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
