# Tests of the CANopen layer (hal/include/ilc/canopen): its parts alone
# (label "canopen"), the master in the cycle executor against the simulated cell
# in-process (label "cell": no vcan, no VM, fast), the candump log checker, and
# no heap across the whole master path (the counting allocator).
if(NOT TARGET ilc_app_simulated)
  return()
endif()
# Every test here is the CANopen layer's. (Given to the directory: gtest_discover_tests
# flattens a list-valued LABELS property, so "canopen;cell" there gave only "canopen".)
set_property(DIRECTORY PROPERTY LABELS canopen)

add_executable(test_canopen_nodes test_canopen_nodes.cpp)
target_link_libraries(test_canopen_nodes PRIVATE ilc::hal GTest::gtest_main ilc_warnings)
gtest_discover_tests(test_canopen_nodes TEST_PREFIX "canopen." PROPERTIES LABELS "canopen" DISCOVERY_TIMEOUT 60)

# The SDO layer: dictionary checks, server and client, every abort path, the
# master's request queue; the CiA 402 drive and the camera as SDO servers.
add_executable(test_sdo test_sdo.cpp test_sdo_request_queue.cpp test_cia402_drive.cpp)
target_link_libraries(test_sdo PRIVATE ilc::hal GTest::gtest_main ilc_warnings)
gtest_discover_tests(test_sdo TEST_PREFIX "canopen." PROPERTIES LABELS "canopen" DISCOVERY_TIMEOUT 60)

# The EDS files of hal/eds/ against the C++ dictionaries, both ways: every
# object of one is in the other with the same type, access, PDO mapping,
# default value, limits and name.
add_executable(dump_dictionary dump_dictionary.cpp)
target_link_libraries(dump_dictionary PRIVATE ilc::hal ilc_warnings)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
string(JOIN " " _ilc_dump_emulator ${CMAKE_CROSSCOMPILING_EMULATOR})  # a cross build runs the dump through it
add_test(NAME canopen.eds_matches_the_dictionary
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_eds.py
                 "${_ilc_dump_emulator} $<TARGET_FILE:dump_dictionary>"
                 ${PROJECT_SOURCE_DIR}/hal/eds/ilc_servo_drive.eds ${PROJECT_SOURCE_DIR}/hal/eds/ilc_servo_camera.eds)
set_tests_properties(canopen.eds_matches_the_dictionary PROPERTIES LABELS "canopen")

# The cell file (hosted): the shipped one and every refusal.
add_executable(test_cell_file test_cell_file.cpp)
target_link_libraries(test_cell_file PRIVATE ilc::hal GTest::gtest_main ilc_warnings)
target_compile_definitions(test_cell_file PRIVATE ILC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_cell_file TEST_PREFIX "canopen." PROPERTIES LABELS "canopen" DISCOVERY_TIMEOUT 60)

add_executable(test_canopen_cell test_canopen_cell.cpp test_log_check.cpp)
target_include_directories(test_canopen_cell PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(test_canopen_cell PRIVATE ilc_app_simulated ilc::timing GTest::gtest_main ilc_warnings)
target_compile_definitions(test_canopen_cell PRIVATE ILC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_canopen_cell TEST_PREFIX "canopen." PROPERTIES LABELS cell DISCOVERY_TIMEOUT 60)

# A two-camera cell (0x10 and 0x12) co-simulated on a loopback bus: the master, CellHardware<.., 2>
# and SlaveCell<.., 2> around a test plant; the stacked features and camera 2's faults.
add_executable(test_canopen_two_cameras test_canopen_two_cameras.cpp)
target_link_libraries(test_canopen_two_cameras PRIVATE ilc::hal GTest::gtest_main ilc_warnings)
gtest_discover_tests(test_canopen_two_cameras TEST_PREFIX "canopen." PROPERTIES LABELS cell DISCOVERY_TIMEOUT 60)

# No operator new / malloc across the master path: master, slaves, codecs,
# co-simulation and the controller in the cycle executor.
ilc_no_heap_test(test_canopen_no_heap test_canopen_no_heap.cpp)
target_link_libraries(test_canopen_no_heap PRIVATE ilc_app_simulated)
target_compile_definitions(test_canopen_no_heap PRIVATE ILC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_canopen_no_heap TEST_PREFIX "canopen." PROPERTIES LABELS cell DISCOVERY_TIMEOUT 60)

# Every portable ilc/canopen header compiles alone for a Cortex-M4F (warnings as errors), and
# the master with the simulated cell over the in-image bus references no heap, exception or
# libatomic symbol (describe.hpp, log_check.hpp and cell_file.hpp are the hosted part: std::string, streams).
if(NOT CMAKE_CROSSCOMPILING)
  find_program(ILC_ARM_NONE_EABI_GXX arm-none-eabi-g++)
  find_program(ILC_ARM_NONE_EABI_NM arm-none-eabi-nm)
  if(ILC_ARM_NONE_EABI_GXX AND ILC_ARM_NONE_EABI_NM)
    add_test(NAME canopen_headers_cortex_m4
      COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/canopen_cortex_m4"
              "-DCXX=${ILC_ARM_NONE_EABI_GXX}" "-DNM=${ILC_ARM_NONE_EABI_NM}" "-DEIGEN_INCLUDE_DIR=${EIGEN3_INCLUDE_DIR}"
              -DINCLUDE_ROOT=hal/include -DHEADER_DIR=ilc/canopen "-DEXTRA_INCLUDE_ROOTS=sim/include"
              "-DEXCLUDE_REGEX=describe\\.hpp|log_check\\.hpp|cell_file\\.hpp"
              "-DINSTANTIATION_TU=${CMAKE_CURRENT_SOURCE_DIR}/canopen_cortex_m_instantiation.cpp"
              -DREQUIRED_SYMBOL=fw_canopen_cycle
              "-DCPU_FLAGS=-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
              -P "${PROJECT_SOURCE_DIR}/tests/cross/compile_bare_metal_headers.cmake")
    set_tests_properties(canopen_headers_cortex_m4 PROPERTIES LABELS "cross" TIMEOUT 600)
  endif()
endif()

# The fault figures (docs/faults.md): one fault per test against the whole
# controller (ILC-NN in the trial sequencer over the master) and the simulated
# cell, co-simulated; the tests write the table into the build tree, and the
# second test fails when docs/faults.md shows another table (it prints the new one).
add_executable(test_fault_figures test_fault_figures.cpp)
target_link_libraries(test_fault_figures PRIVATE ilc_app_simulated ilc::storage GTest::gtest_main ilc_warnings)
target_include_directories(test_fault_figures PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_fault_figures PRIVATE ILC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           ILC_FAULT_TABLE="${CMAKE_CURRENT_BINARY_DIR}/fault_table.md")
add_test(NAME canopen.fault_figures COMMAND test_fault_figures)
set_tests_properties(canopen.fault_figures PROPERTIES LABELS "canopen;cell" FIXTURES_SETUP fault_table TIMEOUT 600)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME canopen.fault_table_in_docs
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_fault_table.py
                 ${CMAKE_CURRENT_BINARY_DIR}/fault_table.md ${PROJECT_SOURCE_DIR}/docs/faults.md)
set_tests_properties(canopen.fault_table_in_docs PROPERTIES LABELS "canopen;cell" FIXTURES_REQUIRED fault_table)
