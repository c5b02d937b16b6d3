# The `v2vlp` executable: one subcommand per file, registered through command.hpp.
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)

add_executable(v2vlp main.cpp options.cpp
  cmd_solve.cpp
  cmd_calibrate.cpp
  cmd_eval.cpp
  cmd_study.cpp study_sim.cpp study_report.cpp
)
target_include_directories(v2vlp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Each subcommand's file has its own kHelp, stop flag and helpers in an anonymous namespace.
set_target_properties(v2vlp PROPERTIES UNITY_BUILD OFF)
target_link_libraries(v2vlp PRIVATE v2vlp::localization v2vlp::io v2vlp::evaluation Boost::program_options v2vlp::warnings)

if(V2VLP_WITH_DDS)
  target_sources(v2vlp PRIVATE
    cmd_vehicle.cpp
    cmd_localizer.cpp
    cmd_record.cpp
  )
  target_link_libraries(v2vlp PRIVATE v2vlp::participants)
endif()
if(V2VLP_WITH_DDS AND V2VLP_WITH_SUMO)
  # The SUMO bridge and the demo (cmd_eval.cpp needs neither and is above).
  target_sources(v2vlp PRIVATE cmd_bridge.cpp cmd_demo.cpp demo_support.cpp)
  target_link_libraries(v2vlp PRIVATE v2vlp::sim_bridge)
endif()

install(TARGETS v2vlp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
