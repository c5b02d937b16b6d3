# v2vlp::sim_bridge — the SUMO co-simulation core: SUMO (libsumo embedded, or libtraci to a
# server) -> vehicle centre poses -> beacons, photodiode samples, ground truth, handed to
# sinks (a CSV writer here; the DDS publisher on top of it). No DDS inside.
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(SUMOLibs REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(v2vlp_sim_bridge
  src/sumo_pose.cpp
  src/geometry.cpp
  src/fleets.cpp
  src/optics.cpp
  src/gnss.cpp
  src/traffic.cpp
  src/libsumo_simulation.cpp
  src/libtraci_simulation.cpp
  src/bridge.cpp
  src/lossy_sink.cpp
  src/csv_sink.cpp
)
add_library(v2vlp::sim_bridge ALIAS v2vlp_sim_bridge)
# Each includes sumo_api_impl.inc for its own SUMO namespace (libsumo, libtraci): one TU each.
# bridge.cpp's Bridge::Impl holds types of its anonymous namespace, which GCC flags
# (-Wsubobject-linkage) in any file but the TU's main one.
set_source_files_properties(src/libsumo_simulation.cpp src/libtraci_simulation.cpp src/bridge.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
set_target_properties(v2vlp_sim_bridge PROPERTIES EXPORT_NAME sim_bridge POSITION_INDEPENDENT_CODE ON)
target_include_directories(v2vlp_sim_bridge PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# libsumo and libtraci both export SUMO's TraCI data types and socket code, built from the
# same sources; one process can hold both (sim_bridge/tests and tests/sumo run both).
target_link_libraries(v2vlp_sim_bridge
  PUBLIC v2vlp::localization
  PRIVATE SUMO::libsumo SUMO::libtraci nlohmann_json::nlohmann_json $<BUILD_INTERFACE:v2vlp::warnings>)
if(SUMO_HOME_DEFAULT)
  target_compile_definitions(v2vlp_sim_bridge PRIVATE V2VLP_SUMO_HOME_DEFAULT="${SUMO_HOME_DEFAULT}")
endif()
target_compile_features(v2vlp_sim_bridge PUBLIC cxx_std_17)

# The DDS publishing layer on top of the core (the seam: DdsSink is one more BridgeSink).
if(V2VLP_WITH_DDS AND TARGET v2vlp::participants)
  target_sources(v2vlp_sim_bridge PRIVATE src/dds_sink.cpp)
  target_link_libraries(v2vlp_sim_bridge PUBLIC v2vlp::participants)
  target_compile_definitions(v2vlp_sim_bridge PUBLIC V2VLP_SIM_BRIDGE_WITH_DDS=1)
endif()

# For tests elsewhere (tests/sumo) that start a SUMO server.
set(V2VLP_SUMO_BINARY "${SUMO_BINARY}" CACHE INTERNAL "the sumo program")
set(V2VLP_SUMO_HOME_DEFAULT "${SUMO_HOME_DEFAULT}" CACHE INTERNAL "SUMO's data directory")

if(V2VLP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
