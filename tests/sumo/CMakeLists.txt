# Integration tests with real SUMO (libsumo embedded, and a `sumo` server through libtraci).
if(NOT TARGET v2vlp::sim_bridge)
  return()  # configured with -DV2VLP_WITH_SUMO=OFF
endif()
add_executable(v2vlp_sumo_tests bridge_highway_test.cpp scenarios_test.cpp sanitizer_defaults.cpp)
target_link_libraries(v2vlp_sumo_tests PRIVATE v2vlp::sim_bridge v2vlp::io GTest::gtest_main v2vlp::warnings)
target_compile_definitions(v2vlp_sumo_tests PRIVATE
  V2VLP_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  V2VLP_SUMO_BINARY="${V2VLP_SUMO_BINARY}"
  V2VLP_SUMO_HOME="${V2VLP_SUMO_HOME_DEFAULT}")
# Leak suppressions for SUMO's XML stack: sanitizer_defaults.cpp.
gtest_discover_tests(v2vlp_sumo_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 COST 5)

# The same bridge publishing over real Fast DDS, when the DDS layer is built.
if(V2VLP_WITH_DDS AND TARGET v2vlp::participants)
  add_executable(v2vlp_sumo_dds_tests bridge_dds_test.cpp sanitizer_defaults.cpp)
  target_link_libraries(v2vlp_sumo_dds_tests PRIVATE v2vlp::sim_bridge GTest::gtest_main v2vlp::warnings)
  target_include_directories(v2vlp_sumo_dds_tests PRIVATE ${PROJECT_SOURCE_DIR}/participants/tests)  # test_domain.hpp
  target_compile_definitions(v2vlp_sumo_dds_tests PRIVATE
    V2VLP_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios"
    V2VLP_TEST_PROFILES="${PROJECT_BINARY_DIR}/qos/v2vlp_profiles.xml"
    V2VLP_TEST_BUILD_DIR="${PROJECT_BINARY_DIR}"
    V2VLP_FASTDDS_ASAN_WORKAROUND=1)
  gtest_discover_tests(v2vlp_sumo_dds_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 COST 5)

  # SUMO's own faults (teleports, arrivals) through the bridge into one localizer per vehicle.
  add_executable(v2vlp_sumo_faults_tests bridge_faults_test.cpp sanitizer_defaults.cpp)
  target_link_libraries(v2vlp_sumo_faults_tests PRIVATE v2vlp::sim_bridge GTest::gtest_main v2vlp::warnings)
  target_include_directories(v2vlp_sumo_faults_tests PRIVATE ${PROJECT_SOURCE_DIR}/participants/tests)
  target_compile_definitions(v2vlp_sumo_faults_tests PRIVATE
    V2VLP_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios"
    V2VLP_TEST_PROFILES="${PROJECT_BINARY_DIR}/qos/v2vlp_profiles.xml"
    V2VLP_TEST_BUILD_DIR="${PROJECT_BINARY_DIR}"
    V2VLP_FASTDDS_ASAN_WORKAROUND=1)
  gtest_discover_tests(v2vlp_sumo_faults_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 COST 35)
endif()
