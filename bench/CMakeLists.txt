# Google Benchmark programs: speed is measured here, never in timed tests.
find_package(benchmark REQUIRED)
add_executable(v2vlp_bench_solvers solvers_bench.cpp)
target_link_libraries(v2vlp_bench_solvers PRIVATE v2vlp::localization benchmark::benchmark_main v2vlp::warnings)

add_executable(v2vlp_bench_window window_bench.cpp)
target_link_libraries(v2vlp_bench_window PRIVATE v2vlp::localization benchmark::benchmark_main v2vlp::warnings)
