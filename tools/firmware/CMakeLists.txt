# Bare-metal firmware examples: the visual-servoing ILC controller on QEMU's MPS2 boards,
# printing over semihosting. See docs/firmware.md.
# Every experiment image runs the controller in the cycle executor over the CANopen master
# against a simulated cell on an in-image bus (src/firmware_experiment.hpp):
#   Cortex-M4F, mps2-an386 (toolchain/arm-none-eabi-cortex-m4.cmake): the controller built at
#     run time through IlcController, model and data in RAM;
#   Cortex-M7, mps2-an500 (toolchain/arm-none-eabi-cortex-m7.cmake): the paper-size model built
#     at compile time and kept in flash, only the data and the rig in RAM.
#
# Two ways to build it, both with a bare-metal toolchain file:
#   - as part of the whole project:  cmake --preset cortex-m4 && cmake --build --preset cortex-m4
#     (or the cortex-m7 preset; the top-level CMakeLists.txt adds this directory when ILC_HOSTED
#     is OFF);
#   - on its own (what tests/firmware does, and what a copied example does):
#       cmake -S tools/firmware -B build/fw -G Ninja \
#             --toolchain toolchain/arm-none-eabi-cortex-m4.cmake -DCMAKE_BUILD_TYPE=Release
#     Inside the ilc-servo tree it takes core/ and the compile settings from ../..; copied
#     elsewhere it uses an installed ilc-servo (find_package(ilc)), or set ILC_SOURCE_DIR.
#
# Images (in the build directory):
#   Cortex-M4 toolchain:
#   ilc_firmware_small.elf  K = 26 samples; RAM region limited to 192 KB, so the link proves
#                           the table fits a typical Cortex-M4 part
#   ilc_firmware_paper.elf  the paper's n=8, m=6, L=9, K=251; needs the board's 4 MB SSRAM
#   ilc_firmware_fault_probe.elf  crashes on purpose (tests/firmware checks fault reporting)
#   Cortex-M7 toolchain:
#   ilc_firmware_m7_paper.elf  the M4 paper image's experiment with the model in flash, linked
#                           against 2 MB of ROM and 1 MiB of RAM (an STM32H743-class part): the
#                           link proves data + bss (the data and the rig) + stack fit 1 MiB
# Run: qemu-system-arm -M mps2-an386 (or mps2-an500) -nographic -monitor none -serial none
#        -semihosting-config enable=on,target=native -kernel <image>.elf
cmake_minimum_required(VERSION 3.25)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(ilc_firmware VERSION 0.1.0 DESCRIPTION "ilc-servo bare-metal firmware example" LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()

  get_filename_component(_ilc_tree "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
  set(ILC_SOURCE_DIR "${_ilc_tree}" CACHE PATH "ilc-servo source tree providing core/ and cmake/")
  if(EXISTS "${ILC_SOURCE_DIR}/core/CMakeLists.txt" AND EXISTS "${ILC_SOURCE_DIR}/cmake/IlcCompileOptions.cmake")
    # The same targets and settings as the full project: ilc::core, ilc_eigen_config (the one
    # place the EIGEN_* defines and -ffp-contract=off are chosen) and ilc_warnings.
    find_package(Eigen3 3.4 REQUIRED NO_MODULE)
    include("${ILC_SOURCE_DIR}/cmake/IlcCompileOptions.cmake")
    add_subdirectory("${ILC_SOURCE_DIR}/core" "${CMAKE_CURRENT_BINARY_DIR}/ilc_core")
    # The portable parts the example runs on: hal/ (frames, codecs, the CANopen master and
    # slaves, the in-image bus) and sim/'s simulated cell.
    add_subdirectory("${ILC_SOURCE_DIR}/hal" "${CMAKE_CURRENT_BINARY_DIR}/ilc_hal")
    add_subdirectory("${ILC_SOURCE_DIR}/sim" "${CMAKE_CURRENT_BINARY_DIR}/ilc_sim")
  else()
    find_package(ilc 0.1 CONFIG REQUIRED)  # an installed ilc-servo: ilc::core, ilc::eigen_config
  endif()
endif()

if(NOT CMAKE_SYSTEM_NAME STREQUAL "Generic" OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  message(FATAL_ERROR "tools/firmware builds bare-metal images only: configure it with "
                      "toolchain/arm-none-eabi-cortex-m4.cmake (got system '${CMAKE_SYSTEM_NAME}', "
                      "compiler '${CMAKE_CXX_COMPILER_ID}')")
endif()
# The board follows the CPU: mps2-an386 (Cortex-M4F) or mps2-an500 (Cortex-M7). In QEMU both
# have ZBT SSRAM1 at 0x00000000 (used as ROM), SSRAM2&3 at 0x20000000 (RAM) and 32 external
# interrupts, so they share the startup code and the linker script template.
if(CMAKE_CXX_FLAGS MATCHES "-mcpu=cortex-m4")
  set(ILC_FIRMWARE_BOARD mps2-an386)
elseif(CMAKE_CXX_FLAGS MATCHES "-mcpu=cortex-m7")
  set(ILC_FIRMWARE_BOARD mps2-an500)
else()
  message(STATUS "tools/firmware: the images target the Cortex-M4F board mps2-an386 and the "
                 "Cortex-M7 board mps2-an500; skipped for flags '${CMAKE_CXX_FLAGS}'")
  return()
endif()

# No heap on the target, enforced at link time: every allocation entry point is wrapped to an
# undefined symbol, so any reference to one (from our code, Eigen, libstdc++ or newlib) fails
# the link with "undefined reference to `__wrap_malloc'" (or _Znwj, ...). newlib's _sbrk
# comes from libgloss (nosys/rdimon), which is deliberately not linked, and the linker script
# defines no heap region. tests/firmware proves the guard fires with probes/heap_probe.cpp.
set(_ilc_heap_symbols
  malloc free calloc realloc reallocf memalign valloc pvalloc aligned_alloc posix_memalign
  _malloc_r _free_r _calloc_r _realloc_r _memalign_r
  _sbrk _sbrk_r sbrk
  _Znwj _Znaj _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t _ZnwjSt11align_val_t _ZnajSt11align_val_t
  _ZdlPv _ZdaPv _ZdlPvj _ZdaPvj _ZdlPvSt11align_val_t _ZdaPvSt11align_val_t
  __cxa_allocate_exception __cxa_throw)
set(ILC_FIRMWARE_NO_HEAP_LINK_OPTIONS "")
foreach(sym IN LISTS _ilc_heap_symbols)
  list(APPEND ILC_FIRMWARE_NO_HEAP_LINK_OPTIONS "LINKER:--wrap=${sym}")
endforeach()

set(_fw "${CMAKE_CURRENT_SOURCE_DIR}")

# hal/ (the CANopen master and slaves, the codecs) runs in the images too: its stack goes into
# the static bound, so it is compiled with the same call-graph output as the firmware sources.
if(TARGET ilc_hal)
  target_compile_options(ilc_hal PRIVATE -fstack-usage -fcallgraph-info=su)
endif()

# Board support and semihosting, compiled into every image (each image is a program of its
# own; this directory defines no library).
set(_ilc_fw_board_sources
  "${_fw}/src/startup_mps2_an386.cpp"
  "${_fw}/src/semihosting.cpp"
  "${_fw}/src/assert_handler.cpp")
# The project's warnings: its ilc_warnings target inside the source tree, the same options
# against an installed ilc-servo (which does not export its warning set).
set(_ilc_fw_warning_options -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# ilc_firmware_add_image(<name> SOURCES ... [DEFINITIONS ...] ROM_LENGTH <len> RAM_LENGTH <len>
#                        STACK_SIZE <bytes>)
# Links <name>.elf for mps2-an386 with its own linker script (memory lengths as given), the
# no-heap link options, a map file, and -fstack-usage / -fcallgraph-info outputs (.su/.ci next
# to the objects) for scripts/stack_report.py.
function(ilc_firmware_add_image name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "EXCLUDE_FROM_ALL" "ROM_LENGTH;RAM_LENGTH;STACK_SIZE" "SOURCES;DEFINITIONS")
  set(ILC_FW_ROM_ORIGIN 0x00000000)
  set(ILC_FW_ROM_LENGTH ${arg_ROM_LENGTH})
  set(ILC_FW_RAM_ORIGIN 0x20000000)
  set(ILC_FW_RAM_LENGTH ${arg_RAM_LENGTH})
  set(ILC_FW_STACK_SIZE ${arg_STACK_SIZE})
  set(script "${CMAKE_CURRENT_BINARY_DIR}/${name}.ld")
  configure_file("${_fw}/linker/mps2_an386.ld.in" "${script}" @ONLY)

  set(exclude "")
  if(arg_EXCLUDE_FROM_ALL)
    set(exclude EXCLUDE_FROM_ALL)
  endif()
  add_executable(${name} ${exclude} ${arg_SOURCES} ${_ilc_fw_board_sources})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS "${script}")
  target_include_directories(${name} PRIVATE "${_fw}/src")
  target_compile_definitions(${name} PRIVATE ${arg_DEFINITIONS})
  target_compile_features(${name} PRIVATE cxx_std_20)
  target_compile_options(${name} PRIVATE -fstack-usage -fcallgraph-info=su)
  target_link_libraries(${name} PRIVATE ilc::core)
  if(TARGET ilc_warnings)
    target_link_libraries(${name} PRIVATE ilc_warnings)
  else()
    target_compile_options(${name} PRIVATE ${_ilc_fw_warning_options})
  endif()
  if(TARGET ilc_sim_cell)
    target_link_libraries(${name} PRIVATE ilc_sim_cell ilc::hal)
  endif()
  target_link_options(${name} PRIVATE
    -nostartfiles --specs=nano.specs
    "-T${script}"
    "LINKER:--gc-sections"
    "LINKER:-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map"
    "LINKER:--print-memory-usage"
    "LINKER:--no-warn-rwx-segments"
    ${ILC_FIRMWARE_NO_HEAP_LINK_OPTIONS})
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND arm-none-eabi-size -A -x "$<TARGET_FILE:${name}>" > "${CMAKE_CURRENT_BINARY_DIR}/${name}.sections.txt"
    COMMAND arm-none-eabi-size "$<TARGET_FILE:${name}>"
    VERBATIM)
endfunction()

# Uses the heap on purpose: linking it must fail (tests/firmware builds it on request), and the
# symbol check must flag its object file, which build_firmware.cmake builds on its own
# (CMakeFiles/ilc_firmware_heap_probe.dir/probes/heap_probe.cpp.obj).
ilc_firmware_add_image(ilc_firmware_heap_probe EXCLUDE_FROM_ALL
  SOURCES "${_fw}/probes/heap_probe.cpp"
  ROM_LENGTH 512K RAM_LENGTH 192K STACK_SIZE 4096)

if(ILC_FIRMWARE_BOARD STREQUAL "mps2-an500")
  # The M4 paper image's experiment with the model in flash (constinit, .rodata in ROM) and only
  # the data and the rig in RAM, linked against the memory of an STM32H743-class part: 2 MB of
  # flash, 1 MiB of RAM (the link fails with "RAM overflow" if .data + .bss + stack do not fit).
  ilc_firmware_add_image(ilc_firmware_m7_paper
    SOURCES "${_fw}/src/firmware_experiment.cpp" "${_fw}/src/firmware_m7_main.cpp"
    ROM_LENGTH 2M RAM_LENGTH 1M STACK_SIZE 16384)
  return()
endif()

set(_experiment "${_fw}/src/firmware_experiment.cpp" "${_fw}/src/firmware_main.cpp")

# (a) A table a Cortex-M4 with 192 KB of RAM can hold (K = 26), linked against a 192 KB RAM
#     region and a 512 KB ROM region: the link fails if it does not fit.
ilc_firmware_add_image(ilc_firmware_small
  SOURCES ${_experiment}
  DEFINITIONS ILC_FIRMWARE_PROFILE=SmallProfile
  ROM_LENGTH 512K RAM_LENGTH 192K STACK_SIZE 16384)

# (b) The paper's sizes, n=8, m=6, L=9, K=251: 1.5 MB of controller state in the board's
#     4 MB SSRAM2&3.
ilc_firmware_add_image(ilc_firmware_paper
  SOURCES ${_experiment}
  DEFINITIONS ILC_FIRMWARE_PROFILE=PaperProfile
  ROM_LENGTH 4M RAM_LENGTH 4M STACK_SIZE 16384)

# Crashes on purpose: proves a fault ends the QEMU run with a failing status.
ilc_firmware_add_image(ilc_firmware_fault_probe
  SOURCES "${_fw}/probes/fault_probe.cpp"
  ROM_LENGTH 512K RAM_LENGTH 192K STACK_SIZE 4096)

