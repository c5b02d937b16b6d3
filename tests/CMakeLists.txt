# Cross-module and end-to-end tests (each module keeps its unit tests in <module>/tests/).
# CLI tests of the `v2vlp` executable live in tests/cli/.
add_subdirectory(package)
add_subdirectory(sumo)  # real-SUMO integration tests; empty unless V2VLP_WITH_SUMO
if(V2VLP_BUILD_APP)  # the tests that run the `v2vlp` executable
  add_subdirectory(cli)
  add_subdirectory(study)
  if(V2VLP_WITH_DDS)
    add_subdirectory(dds)
  endif()
  if(V2VLP_WITH_DDS AND V2VLP_WITH_SUMO)
    add_subdirectory(demo)  # `v2vlp demo` and `v2vlp bridge` end to end
  endif()
endif()
