cmake_minimum_required(VERSION 3.20)
project(v2vlp VERSION 0.1.0 DESCRIPTION "Vehicle-to-vehicle visible light positioning over Fast DDS" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(V2VLP_BUILD_TESTS "Build the tests" ON)
option(V2VLP_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(V2VLP_WITH_DDS "Build the Fast DDS layer (idl/, qos/, participants/)" ON)
option(V2VLP_WITH_SUMO "Build the SUMO bridge (sim_bridge/)" ON)
option(V2VLP_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# OFF: the libraries and their tests only (the sanitizer pass of scripts/test.sh), without the
# `v2vlp` executable and the tests that run it.
option(V2VLP_BUILD_APP "Build the v2vlp executable and its end-to-end tests" ON)
option(V2VLP_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; see scripts/fuzz.sh)" OFF)
# Unity builds: each target's sources compiled a batch at a time, so that Eigen, Fast DDS, gtest
# and nlohmann_json are parsed and instantiated once per batch, not once per file. A full build
# takes about a third less CPU time; editing one file recompiles its batch. scripts/setup.sh turns
# it on (a fresh machine's and the CI's full builds). Files that must compile alone are marked
# SKIP_UNITY_BUILD_INCLUSION beside their targets, with the reason. Test files whose helpers and
# tolerances share names keep them in a namespace named after the file, so that a batch compiles.
option(V2VLP_UNITY_BUILD "Compile each target's sources in batches (CMake unity build)" OFF)
if(V2VLP_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Warnings for the project's own targets only (generated IDL code is not ours to lint).
add_library(v2vlp_warnings INTERFACE)
target_compile_options(v2vlp_warnings INTERFACE -Wall -Wextra -Wpedantic)
add_library(v2vlp::warnings ALIAS v2vlp_warnings)

if(V2VLP_SANITIZE)
  # UBSan without two checks that cost the most compile time and add little here: object-size
  # (AddressSanitizer finds the same out-of-bounds accesses at run time) and vptr (the dynamic
  # type of a polymorphic object at each cast and call: a quarter of a test file's compile time,
  # gtest's fixtures being polymorphic). vptr is kept for participants/, whose content-filter
  # factories downcast the filters they made (below).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr,object-size -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)

if(V2VLP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(localization)
add_subdirectory(io)
add_subdirectory(evaluation)
if(V2VLP_WITH_DDS)
  add_subdirectory(idl)
  add_subdirectory(qos)
  add_subdirectory(participants)
  if(V2VLP_SANITIZE)
    target_compile_options(v2vlp_participants PRIVATE -fsanitize=vptr)
  endif()
endif()
if(V2VLP_WITH_SUMO)  # sim_bridge needs no DDS; its DDS publisher is conditional on V2VLP_WITH_DDS
  add_subdirectory(sim_bridge)
endif()
if(V2VLP_BUILD_APP)
  add_subdirectory(app)
endif()
if(V2VLP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(V2VLP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(V2VLP_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Package config so that another project can find_package(v2vlp) and link v2vlp::localization.
install(EXPORT v2vlpTargets NAMESPACE v2vlp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/v2vlp)
configure_package_config_file(cmake/v2vlpConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/v2vlpConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/v2vlp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/v2vlpConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/v2vlpConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/v2vlpConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/v2vlp)
