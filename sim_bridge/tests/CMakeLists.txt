# Unit tests of the bridge's pieces (no SUMO process needed); real-SUMO runs are in tests/sumo.
add_executable(v2vlp_sim_bridge_tests
  sumo_pose_test.cpp
  geometry_test.cpp
  fleets_test.cpp
  optics_test.cpp
  csv_sink_test.cpp
  lossy_sink_test.cpp
  gnss_test.cpp
  bridge_test.cpp
)
target_link_libraries(v2vlp_sim_bridge_tests PRIVATE v2vlp::sim_bridge v2vlp::io nlohmann_json::nlohmann_json
  GTest::gtest_main v2vlp::warnings)
# bridge_test's noiseless() (a BridgeConfig) would clash with optics_test's (an OpticsConfig).
set_source_files_properties(bridge_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
gtest_discover_tests(v2vlp_sim_bridge_tests DISCOVERY_TIMEOUT 60)
