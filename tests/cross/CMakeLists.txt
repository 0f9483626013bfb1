# Cross-build tests, label "cross". They run on the build machine and drive the cross
# toolchains themselves (needs g++-aarch64-linux-gnu, qemu-user, googletest sources,
# gcc-arm-none-eabi, libstdc++-arm-none-eabi-newlib):
#   cross_aarch64_unit_suite      configure + build the aarch64 preset into ./aarch64 and run its
#                                 unit tests under qemu-aarch64 (labels hil|vm|cross|bench|slow
#                                 excluded); fails if any test fails or none ran
#   cross_core_headers_cortex_m4  every core/include/ilc/core/*.hpp compiles alone for
#                                 Cortex-M4F, and so do the float controller instantiations
#   cross_core_headers_cortex_m7  the same for Cortex-M7 (double-precision FPU)
if(CMAKE_CROSSCOMPILING)
  return()  # orchestration tests: nothing to run on the target itself
endif()

add_test(NAME cross_aarch64_unit_suite
  COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DBINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/aarch64"
          -DJOBS=2 -P "${CMAKE_CURRENT_SOURCE_DIR}/aarch64_suite.cmake")
# It compiles and runs tests with two jobs: reserve both cores of a `ctest -j2` run.
set_tests_properties(cross_aarch64_unit_suite PROPERTIES LABELS "cross" TIMEOUT 1500 PROCESSORS 2)

# CPU flags as in toolchain/arm-none-eabi-cortex-m4.cmake and -m7.cmake.
set(_ilc_cpu_cortex_m4 "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(_ilc_cpu_cortex_m7 "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard")
foreach(cpu cortex_m4 cortex_m7)
  set(cpu_flags "${_ilc_cpu_${cpu}}")
  add_test(NAME cross_core_headers_${cpu}
    COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/core_headers_${cpu}"
            -DCXX=arm-none-eabi-g++ -DNM=arm-none-eabi-nm "-DEIGEN_INCLUDE_DIR=${EIGEN3_INCLUDE_DIR}"
            -DHEADER_DIR=ilc/core "-DINSTANTIATION_TU=${CMAKE_CURRENT_SOURCE_DIR}/core_float_instantiation.cpp"
            "-DCPU_FLAGS=${cpu_flags}"
            -P "${CMAKE_CURRENT_SOURCE_DIR}/compile_bare_metal_headers.cmake")
  set_tests_properties(cross_core_headers_${cpu} PROPERTIES LABELS "cross" TIMEOUT 600)
endforeach()
