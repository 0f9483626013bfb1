# cross_aarch64_unit_suite: configure the project with the aarch64 preset (in a build directory
# of its own), build it, and run its unit tests under qemu-aarch64 (the toolchain file's
# CMAKE_CROSSCOMPILING_EMULATOR). Fails if the configure or build fails, if any test fails, or
# if no test ran at all.
#   cmake -DSOURCE_DIR=<project> -DBINARY_DIR=<dir> [-DPRESET=aarch64] [-DJOBS=2] -P aarch64_suite.cmake
# Tests labelled hil, vm, cross, bench or slow are left out: they need hardware or VMs, drive
# cross builds themselves, or are too slow under emulation.
foreach(var SOURCE_DIR BINARY_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "aarch64_suite.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED PRESET)
  set(PRESET aarch64)
endif()
if(NOT DEFINED JOBS)
  set(JOBS 2)
endif()
set(excluded "hil|vm|cross|bench|slow")

execute_process(
  COMMAND "${CMAKE_COMMAND}" --preset "${PRESET}" -S "${SOURCE_DIR}" -B "${BINARY_DIR}"
  WORKING_DIRECTORY "${SOURCE_DIR}"
  RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "configuring preset ${PRESET} failed (${status})")
endif()

execute_process(COMMAND "${CMAKE_COMMAND}" --build "${BINARY_DIR}" -j "${JOBS}" RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "building preset ${PRESET} failed (${status})")
endif()

# The suite must really run on the target architecture: check one built test program.
file(GLOB_RECURSE candidates LIST_DIRECTORIES false "${BINARY_DIR}/tests/*")
set(checked "")
foreach(file IN LISTS candidates)
  if(NOT checked AND NOT IS_DIRECTORY "${file}" AND NOT file MATCHES "\\.(cmake|txt|json|ninja|o|a|so)$"
     AND NOT file MATCHES "/CMakeFiles/")
    file(READ "${file}" magic LIMIT 20 HEX)
    if(magic MATCHES "^7f454c46")  # ELF
      string(SUBSTRING "${magic}" 36 4 machine)  # e_machine, little-endian: b700 = EM_AARCH64
      if(NOT machine STREQUAL "b700")
        message(FATAL_ERROR "${file} is not an aarch64 executable (e_machine ${machine})")
      endif()
      set(checked "${file}")
    endif()
  endif()
endforeach()
if(NOT checked)
  message(FATAL_ERROR "no test executable found under ${BINARY_DIR}/tests")
endif()
message(STATUS "test programs are aarch64 ELF (checked ${checked})")

execute_process(
  COMMAND "${CMAKE_CTEST_COMMAND}" --test-dir "${BINARY_DIR}" -LE "${excluded}" --no-tests=error
          --output-on-failure -j "${JOBS}"
  RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the aarch64 unit suite failed under qemu-aarch64 (ctest status ${status})")
endif()
