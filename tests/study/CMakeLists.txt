# `v2vlp study`: a short run into a scratch directory, its outputs checked against the model.
find_program(V2VLP_GNUPLOT gnuplot)
add_executable(v2vlp_study_tests study_cli_test.cpp)
target_include_directories(v2vlp_study_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../cli)
target_link_libraries(v2vlp_study_tests PRIVATE v2vlp::io GTest::gtest_main v2vlp::warnings)
target_compile_definitions(v2vlp_study_tests PRIVATE V2VLP_CLI_PATH="$<TARGET_FILE:v2vlp>"
  V2VLP_HAVE_GNUPLOT=$<IF:$<BOOL:${V2VLP_GNUPLOT}>,true,false>)
add_dependencies(v2vlp_study_tests v2vlp)
# One ctest entry for the whole program: the suite shares one study run (SetUpTestSuite), which
# per-test discovery would repeat for every test.
add_test(NAME v2vlp_study_tests COMMAND v2vlp_study_tests)
