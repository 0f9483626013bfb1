# The programs of tools/train and tools/sim_node from their command lines, no
# vcan, no VM (label "cell"):
#   cell.cli_errors                        bad options and configurations are refused
#                                          with a message and the documented status
#   cell.loopback_threads_equal_in_process ilc-train --loopback (the cell on a second
#                                          thread, real time, lockstep and 20 ms) gives
#                                          ilc-demo's files, with and without the world node
#   cell.two_cameras_loopback              ilc-train --loopback with cell.cameras = 2 (cameras
#                                          0x10 and 0x12) gives ilc-demo's files: world node,
#                                          the two-camera cell file, --probe, --record-demo
#   cell.program_conventions               every program of tools/: --help (usage on stdout,
#                                          exit 0) and an unknown option (one line, exit 2)
# (A cross build runs the programs through its emulator.)
if(NOT TARGET ilc-train OR NOT TARGET ilc-sim OR NOT TARGET ilc-demo)
  return()
endif()
add_test(NAME cell.loopback_threads_equal_in_process
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_threaded_loopback.sh ${CMAKE_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/tools/experiment/improved.conf ${CMAKE_CURRENT_BINARY_DIR}/threaded_loopback
          ${CMAKE_CROSSCOMPILING_EMULATOR})
set_tests_properties(cell.loopback_threads_equal_in_process PROPERTIES LABELS "cell" TIMEOUT 180)

add_test(NAME cell.two_cameras_loopback
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_two_camera_loopback.sh ${CMAKE_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/tools/experiment/improved.conf ${CMAKE_CURRENT_BINARY_DIR}/two_cameras_loopback
          ${CMAKE_CROSSCOMPILING_EMULATOR})
set_tests_properties(cell.two_cameras_loopback PROPERTIES LABELS "cell" TIMEOUT 180)

add_test(NAME cell.cli_errors
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli
          ${CMAKE_CROSSCOMPILING_EMULATOR})
set_tests_properties(cell.cli_errors PROPERTIES LABELS "cell" TIMEOUT 60)

set(_ilc_programs)
foreach(program ilc-demo ilc-scenario ilc-train ilc-log-check ilc-cycle-report ilc-sim ilc-determinism
                ilc-step-cost ilc-timing-bench ilc-bench-step)
  if(TARGET ${program})
    list(APPEND _ilc_programs "${program}=$<TARGET_FILE:${program}>")
  endif()
endforeach()
set(_ilc_emulator)
if(CMAKE_CROSSCOMPILING_EMULATOR)
  set(_ilc_emulator ${CMAKE_CROSSCOMPILING_EMULATOR} --)
endif()
add_test(NAME cell.program_conventions
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_program_conventions.sh ${_ilc_emulator} ${_ilc_programs})
set_tests_properties(cell.program_conventions PROPERTIES LABELS "cell" TIMEOUT 60)
