# Google Benchmark programs: speed is measured here, never in timed tests.
find_package(benchmark REQUIRED)
add_executable(v2vlp_bench_solvers solvers_bench.cpp)
target_link_libraries(v2vlp_bench_solvers PRIVATE v2vlp::localization benchmark::benchmark_main v2vlp::warnings)

add_executable(v2vlp_bench_window window_bench.cpp)
target_link_libraries(v2vlp_bench_window PRIVATE v2vlp::localization benchmark::benchmark_main v2vlp::warnings)

# The localization pipeline on recorded SUMO traffic: needs the DDS layer (the pipeline's types)
# and the SUMO bridge (the recording).
if(TARGET v2vlp::sim_bridge AND TARGET v2vlp::participants)
  add_executable(v2vlp_bench_service service_bench.cpp)
  target_link_libraries(v2vlp_bench_service PRIVATE v2vlp::sim_bridge v2vlp::participants benchmark::benchmark_main v2vlp::warnings)
  target_compile_definitions(v2vlp_bench_service PRIVATE V2VLP_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
endif()
