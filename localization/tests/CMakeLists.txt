add_executable(v2vlp_localization_tests
  angles_test.cpp
  channel_test.cpp
  noise_test.cpp
  two_sample_test.cpp
  window_estimator_test.cpp
  heading_bias_test.cpp
  fixed_lights_test.cpp
  characterization_test.cpp
)
target_link_libraries(v2vlp_localization_tests PRIVATE v2vlp::localization GTest::gtest_main v2vlp::warnings)
gtest_discover_tests(v2vlp_localization_tests DISCOVERY_TIMEOUT 60)
