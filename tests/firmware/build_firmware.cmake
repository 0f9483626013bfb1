# Configures and builds tools/firmware on its own (standalone project) with a bare-metal
# toolchain file, as a user who copied the example would. Run by the firmware_build test:
#   cmake -DSOURCE_DIR=<tools/firmware> -DBINARY_DIR=<dir> -DTOOLCHAIN=<file> -P build_firmware.cmake
foreach(var SOURCE_DIR BINARY_DIR TOOLCHAIN)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "build_firmware.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()

execute_process(
  COMMAND "${CMAKE_COMMAND}" -S "${SOURCE_DIR}" -B "${BINARY_DIR}" -G Ninja
          "--toolchain" "${TOOLCHAIN}" "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}"
  RESULT_VARIABLE configure_status)
if(NOT configure_status EQUAL 0)
  message(FATAL_ERROR "configuring ${SOURCE_DIR} with ${TOOLCHAIN} failed (${configure_status})")
endif()
execute_process(
  COMMAND "${CMAKE_COMMAND}" --build "${BINARY_DIR}" -j 2
  RESULT_VARIABLE build_status)
if(NOT build_status EQUAL 0)
  message(FATAL_ERROR "building the firmware images failed (${build_status})")
endif()
# The heap probe's object alone (its image must not link): what the no-heap symbol check is
# shown to flag. Ninja names every object file as a target.
execute_process(
  COMMAND "${CMAKE_COMMAND}" --build "${BINARY_DIR}" --target CMakeFiles/ilc_firmware_heap_probe.dir/probes/heap_probe.cpp.obj
  RESULT_VARIABLE probe_status)
if(NOT probe_status EQUAL 0)
  message(FATAL_ERROR "compiling the heap probe's object failed (${probe_status})")
endif()
