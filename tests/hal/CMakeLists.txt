# Tests of hal/ (CAN frames, buses, candump logs, CANopen dictionary).
if(NOT TARGET ilc_hal)
  return()
endif()

function(ilc_hal_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ilc::hal GTest::gtest GTest::gtest_main ilc_warnings)
endfunction()

ilc_hal_test(test_hal_frame test_frame.cpp)
ilc_hal_test(test_hal_codec test_codec.cpp)
ilc_hal_test(test_hal_candump test_candump.cpp)
ilc_hal_test(test_hal_loopback test_loopback.cpp)
ilc_hal_test(test_hal_sync_counter test_sync_counter.cpp)
ilc_hal_test(test_hal_logging_bus test_logging_bus.cpp)

add_test(NAME hal_frame COMMAND test_hal_frame)
add_test(NAME hal_codec COMMAND test_hal_codec)
add_test(NAME hal_candump COMMAND test_hal_candump)
add_test(NAME hal_loopback COMMAND test_hal_loopback)
add_test(NAME hal_sync_counter COMMAND test_hal_sync_counter)
add_test(NAME hal_logging_bus COMMAND test_hal_logging_bus)
set_tests_properties(hal_frame hal_codec hal_candump hal_loopback hal_sync_counter hal_logging_bus PROPERTIES LABELS "hal" TIMEOUT 120)

# can-utils' own parser (log2long) must accept what CandumpWriter produces.
find_program(ILC_LOG2LONG log2long)
if(ILC_LOG2LONG)
  target_compile_definitions(test_hal_candump PRIVATE ILC_LOG2LONG="${ILC_LOG2LONG}")
endif()
find_program(ILC_LOG2ASC log2asc)
find_program(ILC_ASC2LOG asc2log)
if(ILC_LOG2ASC AND ILC_ASC2LOG)
  target_compile_definitions(test_hal_candump PRIVATE ILC_LOG2ASC="${ILC_LOG2ASC}" ILC_ASC2LOG="${ILC_ASC2LOG}")
endif()

# SocketCAN against a real vcan (Linux only). It needs root and a vcan, which
# tools/with-vcan provides in a QEMU VM; the binary fails (never skips) without one.
if(ILC_HAL_HAS_SOCKETCAN)
  ilc_hal_test(test_hal_socketcan test_socketcan.cpp)
  if(EXISTS ${PROJECT_SOURCE_DIR}/tools/with-vcan)
    add_test(NAME hal_socketcan_vcan COMMAND ${PROJECT_SOURCE_DIR}/tools/with-vcan -- $<TARGET_FILE:test_hal_socketcan>)
    set_tests_properties(hal_socketcan_vcan PROPERTIES LABELS "hal;vm;hil" TIMEOUT 600)
  endif()
endif()

# The DBC (hal/dbc) and the C++ codecs must agree, in both directions.
find_package(Python3 COMPONENTS Interpreter)
add_executable(hal_dbc_golden dbc_golden.cpp)
target_link_libraries(hal_dbc_golden PRIVATE ilc::hal ilc_warnings)
if(Python3_Interpreter_FOUND)
  # The interpreter path, not the imported target: CTest would run a target
  # under CMAKE_CROSSCOMPILING_EMULATOR. The golden program does need it.
  set(_ilc_dbc_args --dbc ${PROJECT_SOURCE_DIR}/hal/dbc/ilc_servo.dbc --dbc ${PROJECT_SOURCE_DIR}/hal/dbc/ilc_servo_fd.dbc)
  set(_ilc_golden --golden $<TARGET_FILE:hal_dbc_golden>)
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    list(JOIN CMAKE_CROSSCOMPILING_EMULATOR "," _ilc_emulator)
    list(APPEND _ilc_golden --emulator "${_ilc_emulator}")
  endif()
  set(_ilc_py ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dbc_check.py)
  add_test(NAME hal_dbc_structure COMMAND ${_ilc_py} structure ${_ilc_dbc_args})
  add_test(NAME hal_dbc_cpp_to_dbc COMMAND ${_ilc_py} cpp-to-dbc ${_ilc_dbc_args} ${_ilc_golden}
           --workdir ${CMAKE_CURRENT_BINARY_DIR}/dbc_cpp_to_dbc)
  add_test(NAME hal_dbc_dbc_to_cpp COMMAND ${_ilc_py} dbc-to-cpp ${_ilc_dbc_args} ${_ilc_golden}
           --workdir ${CMAKE_CURRENT_BINARY_DIR}/dbc_dbc_to_cpp)
  set_tests_properties(hal_dbc_structure hal_dbc_cpp_to_dbc hal_dbc_dbc_to_cpp PROPERTIES LABELS "hal")
  # docs/can.md's bus load table (one and two cameras, classic and FD) from the DBC's frame lengths.
  add_test(NAME hal_bus_load_in_docs COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bus_load.py
           ${_ilc_dbc_args} --doc ${PROJECT_SOURCE_DIR}/docs/can.md)
  set_tests_properties(hal_bus_load_in_docs PROPERTIES LABELS "hal")
endif()

# Counts operator new across a steady-state control cycle (must stay zero).
ilc_no_heap_test(test_hal_noalloc test_noalloc.cpp)
target_link_libraries(test_hal_noalloc PRIVATE ilc::hal)
add_test(NAME hal_noalloc COMMAND test_hal_noalloc)
set_tests_properties(hal_noalloc PROPERTIES LABELS "hal")

add_subdirectory(storage)
