# Tests of the cell over CAN: the simulated nodes (tools/sim_node) and the
# controller's BusPlant (tools/train) on an in-process loopback bus, the
# candump log checker and the programs' command lines - label "cell": no vcan,
# no VM, fast - and, through tools/with-vcan on a host vcan or in the QEMU VM,
# ilc-sim and ilc-train as two processes on vcan0 - labels "hil;vm" (the test
# names keep their historical "hil." prefix). vm_smoke/ belongs to the
# vcan-VM helper.
add_subdirectory(vm_smoke)

if(NOT TARGET ilc_bus_plant OR NOT TARGET ilc_log_check)
  return()
endif()

add_executable(test_hil_loopback test_sim_nodes.cpp test_bus_plant.cpp test_log_check.cpp)
target_include_directories(test_hil_loopback PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_hil_loopback PRIVATE ilc_bus_plant ilc_experiment_app ilc_log_check GTest::gtest_main ilc_warnings)
target_compile_definitions(test_hil_loopback PRIVATE ILC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_hil_loopback TEST_PREFIX "hil.loopback." PROPERTIES LABELS "cell" DISCOVERY_TIMEOUT 60)

# ilc-train --loopback (nodes on a second thread) gives ilc-demo's results.
# (A cross build runs the programs through its emulator.)
add_test(NAME hil.loopback_threads_equal_in_process
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_threaded_loopback.sh ${CMAKE_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/tools/experiment/improved.conf ${CMAKE_CURRENT_BINARY_DIR}/threaded_loopback
          ${CMAKE_CROSSCOMPILING_EMULATOR})
set_tests_properties(hil.loopback_threads_equal_in_process PROPERTIES LABELS "cell" TIMEOUT 120)

# Bad options and configurations are refused with a clear message.
add_test(NAME hil.cli_errors
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli
          ${CMAKE_CROSSCOMPILING_EMULATOR})
set_tests_properties(hil.cli_errors PROPERTIES LABELS "cell" TIMEOUT 60)

# The VM runs this machine's x86-64 kernel and root: native builds only.
if(NOT CMAKE_CROSSCOMPILING AND ILC_HAL_HAS_SOCKETCAN AND TARGET ilc-sim AND TARGET ilc-train
   AND EXISTS ${PROJECT_SOURCE_DIR}/tools/with-vcan)
  # ilc-sim + ilc-train as two processes on a real vcan0 (host, or the QEMU VM):
  # candump's capture passes ilc-log-check and trials.csv equals the loopback run's.
  add_test(NAME hil.vcan.training_equals_loopback
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_hil_training.sh ${PROJECT_SOURCE_DIR}/tools/with-vcan
            ${CMAKE_CURRENT_BINARY_DIR}/vcan_training ${CMAKE_BINARY_DIR}
            ${PROJECT_SOURCE_DIR}/tools/experiment/improved.conf 3 --timeout 400)
  # Alone: the drives' 60 ms RPDO timeout and the 150 ms heartbeat check must
  # not depend on other VMs emulating on the same cores.
  set_tests_properties(hil.vcan.training_equals_loopback PROPERTIES LABELS "hil;vm" TIMEOUT 480 RUN_SERIAL TRUE)

  # Smoke run of the latency benchmark: only that its report is produced and well-formed.
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME hil.bench_smoke
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_outputs.py
              ${PROJECT_SOURCE_DIR}/tools/hil-bench ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke)
    set_tests_properties(hil.bench_smoke PROPERTIES LABELS "slow;vm" TIMEOUT 600 RUN_SERIAL TRUE)
  endif()
endif()
