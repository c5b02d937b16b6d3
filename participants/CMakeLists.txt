# v2vlp::participants — what an in-vehicle application links and attaches to its own
# DomainParticipant: BeaconPublisher, LocalizationService, ... The frame matching and the
# estimators (frame_matcher, estimator) are free of DDS and unit tested without it.
add_library(v2vlp_participants
  src/frame_matcher.cpp
  src/estimator.cpp
  src/window_pose_estimator.cpp
  src/misbehaviour.cpp
  src/fixed_light_tracker.cpp
  src/replay_log.cpp
  src/wire.cpp
  src/topics.cpp
  src/rx_station_filter.cpp
  src/beacon_station_filter.cpp
  src/profiles.cpp
  src/publishers.cpp
  src/subscribers.cpp
  src/localization_service.cpp
  src/participant.cpp
  src/security.cpp
)
add_library(v2vlp::participants ALIAS v2vlp_participants)
# Unity builds (V2VLP_UNITY_BUILD): the estimation files and the DDS files in separate batches.
# Once Fast DDS's headers are in a TU, its operator==(T, const ReturnCode_t&) for any enum T makes
# Eigen's compile-time checks ambiguous wherever Eigen templates are instantiated after them.
set_target_properties(v2vlp_participants PROPERTIES UNITY_BUILD_MODE GROUP)
set_source_files_properties(src/frame_matcher.cpp src/estimator.cpp src/window_pose_estimator.cpp src/misbehaviour.cpp
  src/fixed_light_tracker.cpp src/replay_log.cpp PROPERTIES UNITY_GROUP estimation)
set_source_files_properties(src/wire.cpp src/topics.cpp src/rx_station_filter.cpp src/beacon_station_filter.cpp
  src/profiles.cpp src/publishers.cpp src/subscribers.cpp src/localization_service.cpp src/participant.cpp
  src/security.cpp PROPERTIES UNITY_GROUP dds)
set_target_properties(v2vlp_participants PROPERTIES EXPORT_NAME participants POSITION_INDEPENDENT_CODE ON)
target_include_directories(v2vlp_participants PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(v2vlp_participants
  PUBLIC v2vlp::localization v2vlp::dds_types fastrtps
  # v2vlp::io (CSV) is not installed yet: build tree only.
  PRIVATE $<BUILD_INTERFACE:v2vlp::io> $<BUILD_INTERFACE:v2vlp::warnings>)
target_compile_features(v2vlp_participants PUBLIC cxx_std_17)

install(TARGETS v2vlp_participants EXPORT v2vlpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(V2VLP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
