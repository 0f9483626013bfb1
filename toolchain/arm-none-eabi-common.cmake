# Shared part of the bare-metal Arm toolchain files (arm-none-eabi-cortex-m4.cmake,
# arm-none-eabi-cortex-m7.cmake). The including file sets ILC_ARM_CPU_FLAGS (core,
# instruction set, FPU, float ABI) before including this one.
#
# What every bare-metal translation unit gets, and why:
#   -fno-exceptions -fno-rtti   no unwinder, no __cxa_allocate_exception (heap), no type_info;
#   -ffunction-sections -fdata-sections + --gc-sections   unused code and tables leave the image;
#   -ffp-contract=off           no fused multiply-add: the firmware's float results must equal the
#                               host's bit for bit (ilc_eigen_config repeats it for Eigen users);
#   -fno-threadsafe-statics     no __cxa_guard_* locking for function-local statics (one core, no OS).
if(NOT DEFINED ILC_ARM_CPU_FLAGS)
  message(FATAL_ERROR "arm-none-eabi-common.cmake: include it from a CPU toolchain file that sets ILC_ARM_CPU_FLAGS")
endif()

set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar CACHE FILEPATH "archiver")
set(CMAKE_RANLIB arm-none-eabi-ranlib CACHE FILEPATH "ranlib")
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size")
set(CMAKE_NM arm-none-eabi-nm CACHE FILEPATH "nm")

# A bare-metal test executable cannot link without a linker script and startup code, so the
# compiler checks build a static library instead.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(_ilc_arm_common "${ILC_ARM_CPU_FLAGS} -ffunction-sections -fdata-sections -ffp-contract=off")
set(CMAKE_C_FLAGS_INIT "${_ilc_arm_common}")
set(CMAKE_ASM_FLAGS_INIT "${ILC_ARM_CPU_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${_ilc_arm_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${ILC_ARM_CPU_FLAGS} -Wl,--gc-sections")
unset(_ilc_arm_common)

# Search the target's newlib tree only, never the host's /usr/lib (x86-64 objects).
set(CMAKE_FIND_ROOT_PATH /usr/lib/arm-none-eabi)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Eigen is header-only and architecture-independent, so the host's libeigen3-dev serves the
# target too. Its package directory is outside the target root; name it explicitly rather than
# opening the whole host prefix (which would let find_library pick up x86-64 libraries).
if(NOT DEFINED Eigen3_DIR AND EXISTS /usr/share/eigen3/cmake/Eigen3Config.cmake)
  set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3 package (header-only, architecture-independent)")
endif()
