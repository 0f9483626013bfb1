# ilc-servo: repetitive segmented-training neural-network control (ILC) for
# uncalibrated visual servoing. Top level: it only wires the parts together;
# each part owns its own CMakeLists.txt.
cmake_minimum_required(VERSION 3.25)
project(ilc_servo VERSION 0.1.0 DESCRIPTION "Segmented-training ILC neural-network controller" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

# A bare-metal toolchain (CMAKE_SYSTEM_NAME Generic) builds the core, the
# portable parts of hal/ (frames, codecs, the CANopen layer) and sim/ (the
# simulated cell) and the firmware example: there is no OS for the rest.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(ILC_HOSTED OFF)
else()
  set(ILC_HOSTED ON)
endif()

option(ILC_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(ILC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(ILC_BUILD_HAL "Build hal/ (CAN frames, buses, the CANopen layer; its portable part on bare metal)" ON)
option(ILC_BUILD_SIM "Build sim/ (simulated world and cell; only the portable cell on bare metal)" ON)
option(ILC_BUILD_APP "Build app/ (the application: the experiment on a simulated or real cell; hosted only)" ON)
option(ILC_BUILD_TOOLS "Build tools/ (demo, trainer, benchmarks)" ${ILC_HOSTED})
option(ILC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ILC_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

include(IlcCompileOptions)

add_subdirectory(core)
foreach(part hal sim app tools)
  string(TOUPPER ${part} PART)
  if(ILC_BUILD_${PART} AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()

# The bare-metal firmware example (QEMU mps2-an386, Cortex-M4F) is built by the cortex-m4 preset.
if(NOT ILC_HOSTED AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/tools/firmware/CMakeLists.txt")
  add_subdirectory(tools/firmware)
endif()

if(ILC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(ILC_BUILD_FUZZERS)
  # The fuzz preset: only the fuzz targets (the CTest runs of them live in the
  # ordinary build, tests/fuzz/CMakeLists.txt).
  add_subdirectory(tests/fuzz)
endif()

include(IlcInstall)
