# Unit tests of v2vlp::participants: frame matching and estimators in-process without DDS;
# the RAII services against a real Fast DDS participant in-process (multi-process: tests/dds/).
add_executable(v2vlp_participants_tests
  frame_matcher_test.cpp
  estimator_test.cpp
  window_pose_estimator_test.cpp
  misbehaviour_test.cpp
  fixed_light_tracker_test.cpp
  replay_log_test.cpp
  wire_test.cpp
  service_test.cpp
  rx_station_filter_test.cpp
  beacon_station_filter_test.cpp
  security_test.cpp
  fault_test.cpp
)
target_link_libraries(v2vlp_participants_tests PRIVATE v2vlp::participants GTest::gtest_main v2vlp::warnings)
target_compile_definitions(v2vlp_participants_tests PRIVATE
  V2VLP_TEST_PROFILES="${PROJECT_BINARY_DIR}/qos/v2vlp_profiles.xml"
  V2VLP_TEST_BUILD_DIR="${PROJECT_BINARY_DIR}"
  V2VLP_TEST_MAKE_SECURITY="${PROJECT_SOURCE_DIR}/scripts/make_security.sh"
  V2VLP_TEST_FAULT_PROFILES="${CMAKE_CURRENT_SOURCE_DIR}/fault_test_profiles.xml")
gtest_discover_tests(v2vlp_participants_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
