# The installed, exported package: another CMake project can find_package(v2vlp).
set(_consumer_flags "")
set(_consumer_link "")
if(V2VLP_SANITIZE)
  set(_consumer_flags "-fsanitize=address,undefined")
  set(_consumer_link "-fsanitize=address,undefined")
endif()
add_test(NAME package.find_package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_work "-DCXX_FLAGS=${_consumer_flags}" "-DLINKER_FLAGS=${_consumer_link}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(package.find_package_consumer PROPERTIES TIMEOUT 300)
