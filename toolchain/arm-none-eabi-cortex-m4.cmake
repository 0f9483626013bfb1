# Bare-metal Cortex-M4F: Thumb-2, single-precision FPU (FPv4-SP, 16 double-word registers),
# hard-float ABI (float arguments in s0-s15). Double arithmetic is emulated in software here.
# Use: cmake --preset cortex-m4, or -DCMAKE_TOOLCHAIN_FILE=toolchain/arm-none-eabi-cortex-m4.cmake
set(ILC_ARM_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(ILC_ARM_CPU cortex-m4)
include("${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake")
