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

# Latency over real Fast DDS transports, sample -> RelativePose beside a plain ping-pong: a plain
# program, since what it reports is a distribution (p50/p99/max), not a mean per iteration. It
# takes the rotation rig of the participants tests (rotation_scenario.hpp).
if(TARGET v2vlp::participants)
  find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
  add_executable(v2vlp_bench_latency latency_bench.cpp)
  target_include_directories(v2vlp_bench_latency PRIVATE ${PROJECT_SOURCE_DIR}/participants/tests)
  target_link_libraries(v2vlp_bench_latency PRIVATE v2vlp::participants Boost::program_options v2vlp::warnings)
endif()
