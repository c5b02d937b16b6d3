add_executable(v2vlp_evaluation_tests
  statistics_test.cpp
  truth_test.cpp
  inputs_test.cpp
  evaluate_test.cpp
  recompute_test.cpp
  gnss_diff_test.cpp
  targets_test.cpp
  fixed_lights_eval_test.cpp
)
target_link_libraries(v2vlp_evaluation_tests PRIVATE v2vlp::evaluation v2vlp::io nlohmann_json::nlohmann_json
  GTest::gtest_main v2vlp::warnings)
gtest_discover_tests(v2vlp_evaluation_tests DISCOVERY_TIMEOUT 60)

# `v2vlp eval` as a user runs it: the built executable as a child process (tests/cli's helper).
if(V2VLP_BUILD_APP)  # the executable is defined later (app/); the generator expressions resolve at generation
  add_executable(v2vlp_eval_cli_tests eval_cli_test.cpp)
  target_include_directories(v2vlp_eval_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
  target_link_libraries(v2vlp_eval_cli_tests PRIVATE v2vlp::evaluation v2vlp::io nlohmann_json::nlohmann_json
    GTest::gtest_main v2vlp::warnings)
  target_compile_definitions(v2vlp_eval_cli_tests PRIVATE V2VLP_CLI_PATH="$<TARGET_FILE:v2vlp>")
  add_dependencies(v2vlp_eval_cli_tests v2vlp)
  gtest_discover_tests(v2vlp_eval_cli_tests DISCOVERY_TIMEOUT 60)
endif()
