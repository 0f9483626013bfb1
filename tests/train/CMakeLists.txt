# The programs of tools/train and tools/sim_node from their command lines, no
# vcan, no VM (label "cell"):
#   cell.cli_errors                        bad options and configurations are refused
#                                          with a message and the documented status
#   cell.loopback_threads_equal_in_process ilc-train --loopback (the cell on a second
#                                          thread, real time, lockstep and 20 ms) gives
#                                          ilc-demo's files, with and without the world node
# (A cross build runs the programs through its emulator.)
if(NOT TARGET ilc-train OR NOT TARGET ilc-sim OR NOT TARGET ilc-demo)
  return()
endif()
add_test(NAME cell.loopback_threads_equal_in_process
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_threaded_loopback.sh ${CMAKE_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/tools/experiment/improved.conf ${CMAKE_CURRENT_BINARY_DIR}/threaded_loopback
          ${CMAKE_CROSSCOMPILING_EMULATOR})
set_tests_properties(cell.loopback_threads_equal_in_process PROPERTIES LABELS "cell" TIMEOUT 180)

add_test(NAME cell.cli_errors
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli
          ${CMAKE_CROSSCOMPILING_EMULATOR})
set_tests_properties(cell.cli_errors PROPERTIES LABELS "cell" TIMEOUT 60)
