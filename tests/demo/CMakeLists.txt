# `v2vlp demo` and `v2vlp bridge` as child processes, with real SUMO (libsumo in the demo, a
# `sumo` server through libtraci for the bridge) and real Fast DDS.
find_package(nlohmann_json 3 REQUIRED)
add_executable(v2vlp_demo_tests demo_test.cpp)
target_include_directories(v2vlp_demo_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../cli)  # cli_support.hpp
target_link_libraries(v2vlp_demo_tests PRIVATE v2vlp::evaluation v2vlp::io nlohmann_json::nlohmann_json
  GTest::gtest_main v2vlp::warnings)
target_compile_definitions(v2vlp_demo_tests PRIVATE
  V2VLP_CLI_PATH="$<TARGET_FILE:v2vlp>"
  V2VLP_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  V2VLP_SUMO_BINARY="${V2VLP_SUMO_BINARY}"
  V2VLP_SUMO_HOME="${V2VLP_SUMO_HOME_DEFAULT}")
add_dependencies(v2vlp_demo_tests v2vlp)
# One ctest entry: the suite shares one demo run (SetUpTestSuite), which per-test discovery
# would repeat for every test.
add_test(NAME v2vlp_demo_tests COMMAND v2vlp_demo_tests)
# COST (here and in the other tests/*/CMakeLists.txt): about the test's seconds under the
# sanitizers. `ctest -j` starts the costliest first, so that the longest does not start last and
# run alone on one core; without COST a fresh build tree would run this one, declared last, last.
set_tests_properties(v2vlp_demo_tests PROPERTIES TIMEOUT 300 COST 150)

# The scale benchmark (scripts/scale_bench.sh: generated scenario, `v2vlp bridge`, two
# `v2vlp localizer --station-ids` processes) end to end at a tiny size, so that it cannot rot:
# it must report cars, beacons, samples, truth rows, memory and samples received by the
# services (--check). No timing is judged.
add_test(NAME v2vlp_scale_smoke
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/scale_bench.sh --v2vlp $<TARGET_FILE:v2vlp> --vehicles 10
          --warmup 1 --duration 2 --processes 2 --check --out ${CMAKE_CURRENT_BINARY_DIR}/scale_smoke)
set_tests_properties(v2vlp_scale_smoke PROPERTIES TIMEOUT 180 COST 30
  ENVIRONMENT "SUMO_HOME=${V2VLP_SUMO_HOME_DEFAULT}")
