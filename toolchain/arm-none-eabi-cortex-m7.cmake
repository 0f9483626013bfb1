# Bare-metal Cortex-M7: Thumb-2, FPv5 with double precision (16 double-word registers),
# hard-float ABI. Use: cmake --preset cortex-m7, or
# -DCMAKE_TOOLCHAIN_FILE=toolchain/arm-none-eabi-cortex-m7.cmake
set(ILC_ARM_CPU_FLAGS "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard")
set(ILC_ARM_CPU cortex-m7)
include("${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake")
