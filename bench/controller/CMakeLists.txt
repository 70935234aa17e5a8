find_package(benchmark REQUIRED)
add_executable(bench_controller_tick bench_controller_tick.cpp)
target_link_libraries(bench_controller_tick PRIVATE ahqp::controller benchmark::benchmark_main)
target_compile_definitions(bench_controller_tick PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
