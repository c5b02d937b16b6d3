# v2vlp::evaluation — accuracy of recorded relative poses against ground truth: joins poses.csv
# with truth.csv (and links.csv for coverage; fixes.csv and a light map for the fixed_lights
# method), statistics per scenario, fleet and method,
# report.json / report.md, gnuplot PNGs. No DDS, no SUMO: it works from the files only.
find_package(nlohmann_json 3 REQUIRED)
add_library(v2vlp_evaluation
  src/inputs.cpp
  src/truth.cpp
  src/statistics.cpp
  src/evaluate.cpp
  src/report.cpp
  src/plots.cpp
  src/targets.cpp
)
add_library(v2vlp::evaluation ALIAS v2vlp_evaluation)
set_target_properties(v2vlp_evaluation PROPERTIES EXPORT_NAME evaluation POSITION_INDEPENDENT_CODE ON)
target_include_directories(v2vlp_evaluation PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(v2vlp_evaluation
  # io is public: RunInput carries an io::LightMap (the fixes' active zone).
  PUBLIC v2vlp::localization v2vlp::io
  PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:v2vlp::warnings>)

if(V2VLP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
