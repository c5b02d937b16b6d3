# v2vlp::io — the file formats: CSV tables with named columns, FLEET.json. No DDS, no SUMO.
find_package(nlohmann_json 3 REQUIRED)
add_library(v2vlp_io
  src/csv.cpp
  src/fleet.cpp
  src/light_map.cpp
  src/solve_csv.cpp
)
add_library(v2vlp::io ALIAS v2vlp_io)
set_target_properties(v2vlp_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_include_directories(v2vlp_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(v2vlp_io PUBLIC v2vlp::localization PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:v2vlp::warnings>)

if(V2VLP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
