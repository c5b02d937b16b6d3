# Multi-process tests over real Fast DDS: the `v2vlp` vehicle / localizer / record commands as a
# user runs them. The scenario generator is shared with the participants unit tests.
add_executable(v2vlp_dds_tests pipeline_test.cpp)
target_include_directories(v2vlp_dds_tests PRIVATE ${PROJECT_SOURCE_DIR}/participants/tests)
target_link_libraries(v2vlp_dds_tests PRIVATE v2vlp::participants v2vlp::io GTest::gtest_main v2vlp::warnings)
target_compile_definitions(v2vlp_dds_tests PRIVATE
  V2VLP_EXECUTABLE="$<TARGET_FILE:v2vlp>"
  V2VLP_TEST_PROFILES="${PROJECT_BINARY_DIR}/qos/v2vlp_profiles.xml"
  V2VLP_TEST_BUILD_DIR="${PROJECT_BINARY_DIR}"
  V2VLP_TEST_MAKE_SECURITY="${PROJECT_SOURCE_DIR}/scripts/make_security.sh")
add_dependencies(v2vlp_dds_tests v2vlp)
gtest_discover_tests(v2vlp_dds_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS dds COST 15)
