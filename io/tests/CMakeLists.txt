add_executable(v2vlp_io_tests csv_test.cpp fleet_test.cpp light_map_test.cpp solve_csv_test.cpp)
target_link_libraries(v2vlp_io_tests PRIVATE v2vlp::io GTest::gtest_main v2vlp::warnings)
gtest_discover_tests(v2vlp_io_tests DISCOVERY_TIMEOUT 60)
