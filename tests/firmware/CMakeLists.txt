# Tests of the bare-metal firmware example (tools/firmware), label "cross".
#
# They run on the build machine and drive the Arm toolchain and QEMU themselves:
#   firmware_build             configures + builds tools/firmware STANDALONE with
#                              toolchain/arm-none-eabi-cortex-m4.cmake into ./cortex-m4
#                              (fixture for all the others)
#   firmware_qemu_run          small and paper images run on qemu-system-arm -M mps2-an386,
#                              exit 0, print the documented format and a successful verdict
#   firmware_matches_host      firmware output == host twin output, bit for bit
#   firmware_no_heap_symbols   nm: no malloc/free/_sbrk/operator new/delete/__cxa_* in the images
#                              (and the same check flags a heap-using probe object); the
#                              experiment images contain the CANopen master, the drive slave, the
#                              codecs, the cycle executor, the trial loop (run_trial_loop, the one
#                              the host's experiment runner runs too) and the SDO client, its
#                              request queue and the server (the master configures the in-image
#                              cell over SDO at bring-up)
#   firmware_heap_link_guard   linking a heap-using probe with the firmware options fails
#   firmware_fault_reported    a crashing image exits with the fault status and a fault report
#   firmware_stack_and_size    static stack bound (>= measured peak, <= reserved stack), step()
#                              stack, section sizes
# and for the Cortex-M7 image (the M4 paper experiment with the model in flash, mps2-an500),
# built into ./cortex-m7:
#   firmware_m7_build          configures + builds tools/firmware standalone with
#                              toolchain/arm-none-eabi-cortex-m7.cmake (fixture of the m7 tests)
#   firmware_m7_qemu_run       runs on qemu-system-arm -M mps2-an500, exit 0, documented format
#   firmware_m7_matches_host   image output == its host twin's, bit for bit
#   firmware_m7_matches_m4_paper  its lines == the M4 host twin's paper run (model built at run
#                              time by IlcController's setters), profile name aside, bit for bit
#   firmware_m7_matches_runtime_model  its output == the host twin's with the model built by the
#                              same builder at run time (constant evaluation builds that model)
#   firmware_m7_no_heap_symbols   no heap symbol in the image; the check flags the heap probe; the
#                              image contains the master, the drive slave, the codecs, the
#                              cycle executor and the trial loop
#   firmware_m7_stack_and_size static stack bound, step() stack, sections; .data + .bss + stack
#                              <= 1 MiB; the model is read-only data in ROM
# Needs: gcc-arm-none-eabi, libstdc++-arm-none-eabi-newlib, qemu-system-arm, python3.
if(CMAKE_CROSSCOMPILING)
  return()  # these drive cross tools from the build machine; nothing to run on a target
endif()

find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(fw_source "${PROJECT_SOURCE_DIR}/tools/firmware")
set(fw_build "${CMAKE_CURRENT_BINARY_DIR}/cortex-m4")
set(fw_runner "${fw_source}/scripts/run_qemu.py")
set(here "${CMAKE_CURRENT_SOURCE_DIR}")

# The host twins: the firmware's experiment sources compiled for this machine.
add_executable(ilc_firmware_host_twin
  "${fw_source}/src/firmware_experiment.cpp"
  "${fw_source}/host/host_twin_main.cpp")
target_include_directories(ilc_firmware_host_twin PRIVATE "${fw_source}/src")
target_link_libraries(ilc_firmware_host_twin PRIVATE ilc::core ilc::hal ilc_sim_cell ilc_warnings)
add_executable(ilc_firmware_host_twin_m7
  "${fw_source}/src/firmware_experiment.cpp"
  "${fw_source}/host/host_twin_m7_main.cpp")
target_include_directories(ilc_firmware_host_twin_m7 PRIVATE "${fw_source}/src")
target_link_libraries(ilc_firmware_host_twin_m7 PRIVATE ilc::core ilc::hal ilc_sim_cell ilc_warnings)

add_test(NAME firmware_build
  COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${fw_source}" "-DBINARY_DIR=${fw_build}"
          "-DTOOLCHAIN=${PROJECT_SOURCE_DIR}/toolchain/arm-none-eabi-cortex-m4.cmake"
          -P "${here}/build_firmware.cmake")
# It builds with two jobs: reserve both cores of a `ctest -j2` run.
set_tests_properties(firmware_build PROPERTIES LABELS "cross" FIXTURES_SETUP ilc_firmware_images TIMEOUT 900 PROCESSORS 2)

add_test(NAME firmware_qemu_run
  COMMAND Python3::Interpreter "${here}/check_qemu_run.py" --runner "${fw_runner}"
          --image-dir "${fw_build}" --profile small --profile paper)

add_test(NAME firmware_matches_host
  COMMAND Python3::Interpreter "${here}/compare_with_host.py" --runner "${fw_runner}"
          --twin "$<TARGET_FILE:ilc_firmware_host_twin>"
          --image-dir "${fw_build}" --profile small --profile paper)

add_test(NAME firmware_no_heap_symbols
  COMMAND Python3::Interpreter "${here}/check_no_heap.py"
          --elf "${fw_build}/ilc_firmware_small.elf" --elf "${fw_build}/ilc_firmware_paper.elf"
          --elf "${fw_build}/ilc_firmware_fault_probe.elf"
          --probe-object "${fw_build}/CMakeFiles/ilc_firmware_heap_probe.dir/probes/heap_probe.cpp.obj"
          --experiment-elf "${fw_build}/ilc_firmware_small.elf" --experiment-elf "${fw_build}/ilc_firmware_paper.elf"
          --require "^ilc::canopen::Master::process" --require "^ilc::canopen::DriveSlave::on_sync"
          --require "ilc::loop::CycleExecutor<.*>::resume" --require " ilc::loop::run_trial_loop<"
          --require "ilc::hal::encode_drive_setpoint"
          --require "^ilc::canopen::SdoClient::on_frame" --require "^ilc::canopen::SdoServer::on_request"
          --require "^ilc::canopen::SdoRequestQueue::submit")

add_test(NAME firmware_heap_link_guard
  COMMAND Python3::Interpreter "${here}/check_heap_link_guard.py"
          --cmake "${CMAKE_COMMAND}" --build-dir "${fw_build}")

add_test(NAME firmware_fault_reported
  COMMAND Python3::Interpreter "${here}/check_fault_reported.py" --runner "${fw_runner}"
          --image "${fw_build}/ilc_firmware_fault_probe.elf")

add_test(NAME firmware_stack_and_size
  COMMAND Python3::Interpreter "${here}/check_stack_and_size.py" --runner "${fw_runner}"
          --stack-report "${fw_source}/scripts/stack_report.py"
          --build-dir "${fw_build}" --profile small --profile paper)

set_tests_properties(
  firmware_qemu_run firmware_matches_host firmware_no_heap_symbols firmware_heap_link_guard
  firmware_fault_reported firmware_stack_and_size
  PROPERTIES LABELS "cross" FIXTURES_REQUIRED ilc_firmware_images TIMEOUT 300
             ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)  # no __pycache__ in the source tree
# The link guard builds in the firmware tree; keep other users of it from running concurrently.
set_tests_properties(firmware_build firmware_heap_link_guard PROPERTIES RESOURCE_LOCK ilc_firmware_build_tree)

# --- the Cortex-M7 image: the paper-size model in flash (QEMU mps2-an500) -------------------
set(fw_m7_build "${CMAKE_CURRENT_BINARY_DIR}/cortex-m7")
add_test(NAME firmware_m7_build
  COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${fw_source}" "-DBINARY_DIR=${fw_m7_build}"
          "-DTOOLCHAIN=${PROJECT_SOURCE_DIR}/toolchain/arm-none-eabi-cortex-m7.cmake"
          -P "${here}/build_firmware.cmake")
set_tests_properties(firmware_m7_build PROPERTIES LABELS "cross" FIXTURES_SETUP ilc_firmware_m7_images TIMEOUT 900
                     PROCESSORS 2 RESOURCE_LOCK ilc_firmware_m7_build_tree)

add_test(NAME firmware_m7_qemu_run
  COMMAND Python3::Interpreter "${here}/check_qemu_run.py" --runner "${fw_runner}" --machine mps2-an500
          --image-dir "${fw_m7_build}" --profile m7_paper)

add_test(NAME firmware_m7_matches_host
  COMMAND Python3::Interpreter "${here}/compare_with_host.py" --runner "${fw_runner}" --machine mps2-an500
          --twin "$<TARGET_FILE:ilc_firmware_host_twin_m7>" --image-dir "${fw_m7_build}" --profile m7_paper)

add_test(NAME firmware_m7_matches_m4_paper
  COMMAND Python3::Interpreter "${here}/compare_m7_with_twin.py" --runner "${fw_runner}" --machine mps2-an500
          --image "${fw_m7_build}/ilc_firmware_m7_paper.elf" --twin "$<TARGET_FILE:ilc_firmware_host_twin>"
          --twin-profile paper)

add_test(NAME firmware_m7_matches_runtime_model
  COMMAND Python3::Interpreter "${here}/compare_m7_with_twin.py" --runner "${fw_runner}" --machine mps2-an500
          --image "${fw_m7_build}/ilc_firmware_m7_paper.elf" --twin "$<TARGET_FILE:ilc_firmware_host_twin_m7>"
          --twin-profile m7_paper_runtime)

add_test(NAME firmware_m7_no_heap_symbols
  COMMAND Python3::Interpreter "${here}/check_no_heap.py" --elf "${fw_m7_build}/ilc_firmware_m7_paper.elf"
          --probe-object "${fw_m7_build}/CMakeFiles/ilc_firmware_heap_probe.dir/probes/heap_probe.cpp.obj"
          --experiment-elf "${fw_m7_build}/ilc_firmware_m7_paper.elf"
          --require "^ilc::canopen::Master::process" --require "^ilc::canopen::DriveSlave::on_sync"
          --require "ilc::loop::CycleExecutor<.*>::resume" --require " ilc::loop::run_trial_loop<"
          --require "ilc::hal::encode_drive_setpoint"
          --require "^ilc::canopen::SdoClient::on_frame" --require "^ilc::canopen::SdoServer::on_request"
          --require "^ilc::canopen::SdoRequestQueue::submit")

add_test(NAME firmware_m7_stack_and_size
  COMMAND Python3::Interpreter "${here}/check_stack_and_size.py" --runner "${fw_runner}" --machine mps2-an500
          --stack-report "${fw_source}/scripts/stack_report.py" --build-dir "${fw_m7_build}" --profile m7_paper
          --max-ram 1048576 --rom-symbol "g_model$")

set_tests_properties(
  firmware_m7_qemu_run firmware_m7_matches_host firmware_m7_matches_m4_paper firmware_m7_matches_runtime_model
  firmware_m7_no_heap_symbols firmware_m7_stack_and_size
  PROPERTIES LABELS "cross" FIXTURES_REQUIRED ilc_firmware_m7_images TIMEOUT 300
             ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
