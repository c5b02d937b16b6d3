# QoS profiles: copied next to the build's executables (build/qos/) at configure time, where
# the participants look for them relative to the executable, and installed to share/v2vlp/qos/.
set(V2VLP_QOS_FILES v2vlp_profiles.xml)
foreach(f IN LISTS V2VLP_QOS_FILES)
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/${f} COPYONLY)
endforeach()
install(FILES ${V2VLP_QOS_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/v2vlp/qos)
