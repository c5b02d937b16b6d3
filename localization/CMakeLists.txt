# v2vlp::localization — the estimation core. Eigen and Boost only: no DDS, no SUMO.
add_library(v2vlp_localization
  src/channel.cpp
  src/noise.cpp
  src/two_sample.cpp
  src/trajectory.cpp
  src/window_estimator.cpp
  src/heading_bias.cpp
  src/fixed_lights.cpp
  src/characterization.cpp
)
add_library(v2vlp::localization ALIAS v2vlp_localization)
# The longest file to compile (a minute): alone, it compiles beside the unity batch of the rest
# instead of lengthening it, and every other target waits for this library.
set_source_files_properties(src/window_estimator.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
set_target_properties(v2vlp_localization PROPERTIES EXPORT_NAME localization OUTPUT_NAME v2vlp_localization
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(v2vlp_localization PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(v2vlp_localization
  PUBLIC Eigen3::Eigen Boost::headers
  PRIVATE $<BUILD_INTERFACE:v2vlp::warnings>)
target_compile_features(v2vlp_localization PUBLIC cxx_std_17)

install(TARGETS v2vlp_localization EXPORT v2vlpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(V2VLP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
