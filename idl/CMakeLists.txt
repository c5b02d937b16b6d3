# v2vlp::dds_types — C++ for the IDL types, generated at build time by fastddsgen into the build
# tree (never into the source tree). -typeobject: the content filter of LocalizationService and
# dynamic tools (fastdds shm/discovery, Fast DDS monitor) need the types' TypeObjects.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(V2VLP_IDL ${CMAKE_CURRENT_SOURCE_DIR}/v2vlp_types.idl)
set(V2VLP_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(V2VLP_IDL_GENERATED
  ${V2VLP_IDL_OUT}/v2vlp_types.cxx
  ${V2VLP_IDL_OUT}/v2vlp_types.h
  ${V2VLP_IDL_OUT}/v2vlp_typesPubSubTypes.cxx
  ${V2VLP_IDL_OUT}/v2vlp_typesPubSubTypes.h
  ${V2VLP_IDL_OUT}/v2vlp_typesTypeObject.cxx
  ${V2VLP_IDL_OUT}/v2vlp_typesTypeObject.h)

add_custom_command(
  OUTPUT ${V2VLP_IDL_GENERATED}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${V2VLP_IDL_OUT}
  COMMAND ${FASTDDSGEN} -typeobject -replace -d ${V2VLP_IDL_OUT} ${V2VLP_IDL}
  COMMAND ${CMAKE_COMMAND} -DFILE=${V2VLP_IDL_OUT}/v2vlp_types.cxx -P ${CMAKE_CURRENT_SOURCE_DIR}/strip_type_registration.cmake
  DEPENDS ${V2VLP_IDL} ${CMAKE_CURRENT_SOURCE_DIR}/strip_type_registration.cmake
  COMMENT "fastddsgen: generating C++ for v2vlp_types.idl"
  VERBATIM)

add_library(v2vlp_dds_types ${V2VLP_IDL_GENERATED})
add_library(v2vlp::dds_types ALIAS v2vlp_dds_types)
set_target_properties(v2vlp_dds_types PROPERTIES EXPORT_NAME dds_types POSITION_INDEPENDENT_CODE ON)
# SYSTEM: the generated code is not ours to lint; warnings in it must not drown ours.
target_include_directories(v2vlp_dds_types SYSTEM PUBLIC
  $<BUILD_INTERFACE:${V2VLP_IDL_OUT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/v2vlp/msg>)
target_link_libraries(v2vlp_dds_types PUBLIC fastrtps fastcdr)

install(TARGETS v2vlp_dds_types EXPORT v2vlpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${V2VLP_IDL_OUT}/v2vlp_types.h ${V2VLP_IDL_OUT}/v2vlp_typesPubSubTypes.h
  ${V2VLP_IDL_OUT}/v2vlp_typesTypeObject.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/v2vlp/msg)
install(FILES ${V2VLP_IDL} DESTINATION ${CMAKE_INSTALL_DATADIR}/v2vlp/idl)
