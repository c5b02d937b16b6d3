# libFuzzer targets for every input that comes from outside (issue 5, "Fuzzing"). Built only by
# clang (libFuzzer ships with it). scripts/fuzz.sh configures the whole tree for this: clang,
# V2VLP_SANITIZE=ON (ASan+UBSan everywhere) and -fsanitize=fuzzer-no-link in CMAKE_CXX_FLAGS, so
# that the library code is coverage-instrumented too, not only the targets.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(STATUS "V2VLP_BUILD_FUZZ: libFuzzer needs clang (the C++ compiler is ${CMAKE_CXX_COMPILER_ID}): "
                 "fuzz targets skipped; scripts/fuzz.sh configures a clang build")
  return()
endif()
if(NOT V2VLP_SANITIZE OR NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(WARNING "V2VLP_BUILD_FUZZ: the libraries are not built with V2VLP_SANITIZE=ON and "
                  "-fsanitize=fuzzer-no-link: fuzzing them is blind and unchecked (use scripts/fuzz.sh)")
endif()

set(V2VLP_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_custom_target(v2vlp_fuzz)  # builds every target below

function(v2vlp_add_fuzz name)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_compile_options(${name}_fuzz PRIVATE ${V2VLP_FUZZ_FLAGS})
  target_link_options(${name}_fuzz PRIVATE ${V2VLP_FUZZ_FLAGS})
  target_include_directories(${name}_fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name}_fuzz PRIVATE ${ARGN} v2vlp::warnings)
  add_dependencies(v2vlp_fuzz ${name}_fuzz)
endfunction()

v2vlp_add_fuzz(solve_csv v2vlp::io v2vlp::localization)
v2vlp_add_fuzz(fleet_json v2vlp::io v2vlp::localization)
v2vlp_add_fuzz(two_sample v2vlp::localization)
v2vlp_add_fuzz(window_estimator v2vlp::localization)
if(V2VLP_WITH_DDS)  # the replay reader and the frame matcher live in participants/
  v2vlp_add_fuzz(replay_csv v2vlp::participants v2vlp::localization)
  v2vlp_add_fuzz(frame_matcher v2vlp::participants v2vlp::dds_types v2vlp::localization)
endif()
