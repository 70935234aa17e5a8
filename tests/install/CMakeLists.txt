# Installs the built project into a scratch prefix and builds a tiny consumer against it with
# find_package(ahqp) and ahqp::ahqp, then runs it.
add_test(NAME install.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DAHQP_BUILD_DIR=${CMAKE_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install.find_package_consumer PROPERTIES TIMEOUT 600)
