# A user's view: install the project, then configure and build a tiny
# consumer with find_package(ilc) + target_link_libraries(app ilc::core) and
# run it. Proves the exported targets, the config file and the include paths.
add_test(NAME install_consumer_find_package
  COMMAND ${CMAKE_COMMAND}
    -DILC_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install_consumer_find_package PROPERTIES LABELS "install" TIMEOUT 600)
