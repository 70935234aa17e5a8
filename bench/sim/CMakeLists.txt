find_package(benchmark REQUIRED)

add_executable(bench_sim_plant bench_plant_step.cpp)
target_link_libraries(bench_sim_plant PRIVATE ahqp::sim benchmark::benchmark)
target_compile_definitions(bench_sim_plant PRIVATE AHQP_SOURCE_DIR="${AHQP_SOURCE_DIR}")
