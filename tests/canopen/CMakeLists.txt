# Tests of the CANopen layer (hal/include/ilc/canopen): its parts alone
# (label "canopen"), the master in the cycle executor against the simulated cell
# in-process (label "cell": no vcan, no VM, fast), the candump log checker, and
# no heap across the whole master path (the counting allocator).
if(NOT TARGET ilc_experiment)
  return()
endif()

add_executable(test_canopen_nodes test_canopen_nodes.cpp)
target_link_libraries(test_canopen_nodes PRIVATE ilc::hal GTest::gtest_main ilc_warnings)
gtest_discover_tests(test_canopen_nodes TEST_PREFIX "canopen." PROPERTIES LABELS "canopen" DISCOVERY_TIMEOUT 60)

add_executable(test_canopen_cell test_canopen_cell.cpp test_log_check.cpp)
target_link_libraries(test_canopen_cell PRIVATE ilc_experiment ilc::timing GTest::gtest_main ilc_warnings)
target_compile_definitions(test_canopen_cell PRIVATE ILC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_canopen_cell TEST_PREFIX "canopen." PROPERTIES LABELS "canopen;cell" DISCOVERY_TIMEOUT 60)

# No operator new / malloc across the master path: master, slaves, codecs,
# co-simulation and the controller in the cycle executor.
ilc_no_heap_test(test_canopen_no_heap test_canopen_no_heap.cpp)
target_link_libraries(test_canopen_no_heap PRIVATE ilc_experiment)
target_compile_definitions(test_canopen_no_heap PRIVATE ILC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_canopen_no_heap TEST_PREFIX "canopen." PROPERTIES LABELS "canopen;cell" DISCOVERY_TIMEOUT 60)
