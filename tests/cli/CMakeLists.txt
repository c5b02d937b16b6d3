# CLI tests: GoogleTest programs that run the built `v2vlp` executable as a child process on
# generated CSV files and check its output, messages and exit status.
add_executable(v2vlp_cli_tests
  solve_cli_test.cpp
  calibrate_cli_test.cpp
)
target_link_libraries(v2vlp_cli_tests PRIVATE v2vlp::localization v2vlp::io GTest::gtest_main v2vlp::warnings)
target_compile_definitions(v2vlp_cli_tests PRIVATE V2VLP_CLI_PATH="$<TARGET_FILE:v2vlp>")
add_dependencies(v2vlp_cli_tests v2vlp)
gtest_discover_tests(v2vlp_cli_tests DISCOVERY_TIMEOUT 60)
