# Tests of the cycle loop (core/include/ilc/loop, header-only), of its Linux side (hal/:
# ilc::timing) and of the timing
# programs (tools/timing). Labels: "loop" (fast, deterministic: fake clocks, exact
# hashes), "slow" (valgrind, a 2 s run next to cyclictest), "cross" (arm-none-eabi compile).
#
#   test_timing_loop              GoogleTest: rings (incl. two-thread stress), histogram,
#                                 overrun policies, executor with fake clock / tick source,
#                                 trial sequencer, trial loop (run_trial_loop)
#   test_timing_no_heap           GoogleTest: no operator new / malloc in whole ILC trials run
#                                 by the executor (built without NDEBUG, malloc wrapped)
#   test_timing_linux             GoogleTest: CLOCK_MONOTONIC sleeps, real-time set-up reports
#                                 (granted, and refused after dropping privileges), log drain
#   test_timing_determinism       GoogleTest: the determinism scenario in-process
#   timing_determinism_expected_hashes   ilc-determinism's report == expected_hashes.txt
#                                 (generated on x86-64; run by every architecture's suite)
#   timing_determinism_opt_levels ilc-determinism (build type) == -O0 == -O2 builds
#   timing_step_cost_constant     (slow) callgrind: normal steps within 1 %, repeatable
#   timing_bench_smoke            (slow) tools/timing-bench --cycles 2000: files well-formed
#   timing_loop_headers_cortex_m4 (cross) loop headers + instantiations for Cortex-M4F, no heap
find_package(Threads REQUIRED)

function(ilc_timing_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ilc::core ilc_warnings GTest::gtest_main Threads::Threads)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} PROPERTIES LABELS "loop" DISCOVERY_TIMEOUT 120)
endfunction()

# Header-only parts: need nothing but ilc::core.
ilc_timing_gtest(test_timing_loop
  test_spsc_ring.cpp test_overwriting_ring.cpp test_latency_histogram.cpp test_overrun_policy.cpp
  test_cycle_executor.cpp test_external_trigger.cpp test_trial_sequencer.cpp test_trial_loop.cpp)

if(NOT CMAKE_CROSSCOMPILING)
  find_program(ILC_ARM_NONE_EABI_GXX arm-none-eabi-g++)
  find_program(ILC_ARM_NONE_EABI_NM arm-none-eabi-nm)
  if(ILC_ARM_NONE_EABI_GXX AND ILC_ARM_NONE_EABI_NM)
    add_test(NAME timing_loop_headers_cortex_m4
      COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/loop_headers_cortex_m4"
              "-DCXX=${ILC_ARM_NONE_EABI_GXX}" "-DNM=${ILC_ARM_NONE_EABI_NM}" "-DEIGEN_INCLUDE_DIR=${EIGEN3_INCLUDE_DIR}"
              -DHEADER_DIR=ilc/loop "-DINSTANTIATION_TU=${CMAKE_CURRENT_SOURCE_DIR}/loop_cortex_m_instantiation.cpp"
              -DREQUIRED_SYMBOL=fw_run_clock_trial
              "-DCPU_FLAGS=-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
              -P "${PROJECT_SOURCE_DIR}/tests/cross/compile_bare_metal_headers.cmake")
    set_tests_properties(timing_loop_headers_cortex_m4 PROPERTIES LABELS "cross" TIMEOUT 600)
  else()
    message(STATUS "tests/loop: arm-none-eabi-g++ not found (gcc-arm-none-eabi): timing_loop_headers_cortex_m4 not registered")
  endif()
endif()

if(NOT TARGET ilc_timing OR NOT TARGET ilc_synthetic_plant)
  message(STATUS "tests/loop: the Linux loop port (hal/) or the synthetic plant (sim/) is not built: only the header-only loop tests are registered")
  return()
endif()

ilc_timing_gtest(test_timing_linux test_linux_timing.cpp)
target_link_libraries(test_timing_linux PRIVATE ilc::timing)

ilc_timing_gtest(test_timing_determinism test_determinism_scenario.cpp
  ${PROJECT_SOURCE_DIR}/sim/src/timing/determinism_scenario.cpp)
target_link_libraries(test_timing_determinism PRIVATE ilc::timing ilc_synthetic_plant)

# The no-heap proof must be built WITHOUT NDEBUG (Eigen's guard is an eigen_assert);
# malloc & co. are wrapped at link time so that every call is counted.
ilc_no_heap_test(test_timing_no_heap test_loop_no_heap.cpp)
target_link_libraries(test_timing_no_heap PRIVATE ilc::timing ilc_synthetic_plant)
target_include_directories(test_timing_no_heap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(test_timing_no_heap PROPERTIES LABELS "loop" DISCOVERY_TIMEOUT 120)

# Determinism across builds. add_test with a target name prefixes the cross
# emulator itself; the comparison script gets it passed explicitly.
add_test(NAME timing_determinism_expected_hashes
  COMMAND ilc-determinism --expect ${CMAKE_CURRENT_SOURCE_DIR}/expected_hashes.txt)
set(_ilc_emulator "")
if(CMAKE_CROSSCOMPILING_EMULATOR)
  string(REPLACE ";" "|" _ilc_emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
endif()
add_test(NAME timing_determinism_opt_levels
  COMMAND "${CMAKE_COMMAND}"
          "-DPROGRAMS=$<TARGET_FILE:ilc-determinism>|$<TARGET_FILE:ilc-determinism-O0>|$<TARGET_FILE:ilc-determinism-O2>"
          "-DEMULATOR=${_ilc_emulator}" -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_determinism_builds.cmake)
set_tests_properties(timing_determinism_expected_hashes timing_determinism_opt_levels PROPERTIES LABELS "loop" TIMEOUT 300)

if(NOT CMAKE_CROSSCOMPILING)
  find_package(Python3 COMPONENTS Interpreter)
  find_program(ILC_VALGRIND valgrind)
  if(ILC_SANITIZE)
    message(STATUS "tests/loop: sanitizer build: timing_step_cost_constant not registered (valgrind cannot run ASan binaries)")
  elseif(TARGET ilc-step-cost AND ILC_VALGRIND AND Python3_Interpreter_FOUND)
    add_test(NAME timing_step_cost_constant
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/timing/step_cost_report.py
              --program $<TARGET_FILE:ilc-step-cost> --valgrind ${ILC_VALGRIND}
              --work ${CMAKE_CURRENT_BINARY_DIR}/step_cost --max-spread-percent 1.0 --repeat 2
              --json ${CMAKE_CURRENT_BINARY_DIR}/step_cost/step_cost.json)
    set_tests_properties(timing_step_cost_constant PROPERTIES LABELS "slow" TIMEOUT 600)
  else()
    message(STATUS "tests/loop: valgrind, valgrind/callgrind.h or python3 missing: timing_step_cost_constant not registered")
  endif()

  find_program(ILC_CYCLICTEST cyclictest)
  find_program(ILC_BASH bash)
  if(ILC_CYCLICTEST AND ILC_BASH AND Python3_Interpreter_FOUND)
    add_test(NAME timing_bench_smoke
      COMMAND ${ILC_BASH} -c "\"$0\" --cycles 2000 --program \"$1\" --out \"$2\" && \"$3\" \"$4\" \"$2\" 2000"
              ${PROJECT_SOURCE_DIR}/tools/timing-bench $<TARGET_FILE:ilc-timing-bench>
              ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke ${Python3_EXECUTABLE}
              ${CMAKE_CURRENT_SOURCE_DIR}/check_timing_bench_output.py)
    # Two real-time loops of 2 s each; keep the machine's other tests off it meanwhile.
    set_tests_properties(timing_bench_smoke PROPERTIES LABELS "slow" TIMEOUT 300 RUN_SERIAL TRUE)
  else()
    message(STATUS "tests/loop: cyclictest (rt-tests), bash or python3 missing: timing_bench_smoke not registered")
  endif()
endif()
