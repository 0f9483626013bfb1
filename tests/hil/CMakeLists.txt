# The cell over a real SocketCAN vcan0 - on a host vcan, or in the QEMU VM when
# the host has none (tools/with-vcan): ilc-sim and ilc-train as two processes,
# labels "hil;vm". vm_smoke/ belongs to the vcan-VM helper.
add_subdirectory(vm_smoke)

# The VM runs this machine's x86-64 kernel and root: native builds only.
if(NOT CMAKE_CROSSCOMPILING AND ILC_HAL_HAS_SOCKETCAN AND TARGET ilc-sim AND TARGET ilc-train
   AND TARGET ilc-log-check AND EXISTS ${PROJECT_SOURCE_DIR}/tools/with-vcan)
  # ilc-sim + ilc-train as two processes on a real vcan0 (host, or the QEMU VM):
  # candump's capture passes ilc-log-check and trials.csv equals the loopback run's.
  #   training_equals_loopback   the world node resets the world between trials
  #   reset_through_drives       no world node: six drives and a camera, the master
  #                              returns the arm to the start through the drives
  #   boot_from_cell_file        the same, configured over SDO by ilc-train --cell
  foreach(variant IN ITEMS "training_equals_loopback;world" "reset_through_drives;drives" "boot_from_cell_file;cell")
    list(GET variant 0 name)
    list(GET variant 1 reset)
    add_test(NAME hil.vcan.${name}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_hil_training.sh ${PROJECT_SOURCE_DIR}/tools/with-vcan
              ${CMAKE_CURRENT_BINARY_DIR}/vcan_${name} ${CMAKE_BINARY_DIR}
              ${PROJECT_SOURCE_DIR}/tools/experiment/improved.conf 3 ${reset} --timeout 400)
    # Alone: the 150 ms heartbeat check (and the drives' RPDO timeout, 1 s here) must
    # not depend on other VMs emulating on the same cores.
    set_tests_properties(hil.vcan.${name} PROPERTIES LABELS "hil;vm" TIMEOUT 480 RUN_SERIAL TRUE)
  endforeach()

  # The same with two cameras (ILC_HIL_CAMERAS=2: --set cell.cameras=2 for every run):
  # ilc-sim's second camera answers every SYNC as node 0x12, ilc-train trains on 16
  # features; candump's capture passes ilc-log-check --cameras 2, trials.csv equals
  # ilc-demo's, and a cell whose camera 2 alone is elsewhere is refused.
  #   two_cameras                 the world node resets the world between trials
  #   two_cameras_through_drives  no world node: ilc-train trains from the teach (16
  #                               columns) and the probe's bounds, with no simulator
  #   two_cameras_from_cell_file  the same, configured over SDO by ilc-train --cell
  #                               hal/cells/ilc-sim-two-cameras.cell ([camera2]: 0x12 too)
  foreach(variant IN ITEMS "two_cameras;world" "two_cameras_through_drives;drives" "two_cameras_from_cell_file;cell")
    list(GET variant 0 name)
    list(GET variant 1 reset)
    add_test(NAME hil.vcan.${name}
      COMMAND ${CMAKE_COMMAND} -E env ILC_HIL_CAMERAS=2
              bash ${CMAKE_CURRENT_SOURCE_DIR}/run_hil_training.sh ${PROJECT_SOURCE_DIR}/tools/with-vcan
              ${CMAKE_CURRENT_BINARY_DIR}/vcan_${name} ${CMAKE_BINARY_DIR}
              ${PROJECT_SOURCE_DIR}/tools/experiment/improved.conf 3 ${reset} --timeout 400)
    set_tests_properties(hil.vcan.${name} PROPERTIES LABELS "hil;vm" TIMEOUT 480 RUN_SERIAL TRUE)
  endforeach()

  # The probe over the bus on a cell with no world node (tools/experiment/real-cell.conf):
  # ilc-train --can vcan0 --reset drives --probe FILE measures the Jacobian through the
  # drives and the camera only, then trains from it; equal to ilc-demo --reset drives --probe.
  add_test(NAME hil.vcan.probe_through_drives
    COMMAND ${CMAKE_COMMAND} -E env ILC_HIL_PROBE=1
            bash ${CMAKE_CURRENT_SOURCE_DIR}/run_hil_training.sh ${PROJECT_SOURCE_DIR}/tools/with-vcan
            ${CMAKE_CURRENT_BINARY_DIR}/vcan_probe_through_drives ${CMAKE_BINARY_DIR}
            ${PROJECT_SOURCE_DIR}/tools/experiment/real-cell.conf 2 drives --timeout 700)
  set_tests_properties(hil.vcan.probe_through_drives PROPERTIES LABELS "hil;vm" TIMEOUT 800 RUN_SERIAL TRUE)

  # The independent test master (Python, python-can + the EDS file, CiA 301/402 only)
  # brings up drive 1 of ilc-sim: identity, remap, mode 9, enable sequence, set-points.
  add_test(NAME hil.vcan.eds_test_master
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_eds_master.sh ${PROJECT_SOURCE_DIR}/tools/with-vcan
            ${CMAKE_CURRENT_BINARY_DIR}/vcan_eds_test_master ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} --timeout 300)
  set_tests_properties(hil.vcan.eds_test_master PROPERTIES LABELS "hil;vm" TIMEOUT 420 RUN_SERIAL TRUE)

  # Teach over the bus: ilc-sim plays the teacher, ilc-train --record-demo records it
  # over vcan0, ilc-train --demo trains from the file (2 trials, one VM boot).
  add_test(NAME hil.vcan.record_then_train
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_hil_teach.sh ${PROJECT_SOURCE_DIR}/tools/with-vcan
            ${CMAKE_CURRENT_BINARY_DIR}/vcan_record_then_train ${CMAKE_BINARY_DIR}
            ${PROJECT_SOURCE_DIR}/tools/experiment/improved.conf 2 --timeout 400)
  set_tests_properties(hil.vcan.record_then_train PROPERTIES LABELS "hil;vm" TIMEOUT 480 RUN_SERIAL TRUE)

  # Smoke run of the latency benchmark: only that its report is produced and well-formed.
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME hil.bench_smoke
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_outputs.py
              ${PROJECT_SOURCE_DIR}/tools/hil-bench ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke)
    set_tests_properties(hil.bench_smoke PROPERTIES LABELS "slow;vm" TIMEOUT 600 RUN_SERIAL TRUE)
  endif()
endif()
