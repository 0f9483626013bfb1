# tools/timing: the determinism / step-cost / timing programs. Their parts live
# in the libraries: the Linux side of the loop (clock, real-time set-up, log
# drain: ilc::timing in hal/), the synthetic paper-sized plant, its controller
# set-up and the determinism scenario (sim/include/ilc/timing, sim/src/timing).
#   ilc-determinism           fixed scenario -> hashes of commands, tables, Broyden
#   ilc-determinism-O0/-O2    the same source at -O0 (asserts on) and -O2 (the determinism tests
#                             compare their reports with the build type's binary)
#   ilc-step-cost             per-step instruction counts under callgrind
#                             (step_cost_report.py runs valgrind and checks the spread)
#   ilc-timing-bench          100k cycles at 1 ms on the host (tools/timing-bench)
# The no-heap, OS-independent loop parts are header-only in core/include/ilc/loop/.
if(NOT TARGET ilc_timing OR NOT TARGET ilc_synthetic_plant)
  return()
endif()

# The determinism program, once per optimisation level. Flags come last on the
# command line, so the per-target -O wins over CMAKE_CXX_FLAGS_<CONFIG>; the
# scenario's source is compiled into each, at that level.
set(_ilc_determinism_sources ${PROJECT_SOURCE_DIR}/sim/src/timing/determinism_scenario.cpp determinism/determinism_main.cpp)
function(ilc_determinism_program name)
  add_executable(${name} ${_ilc_determinism_sources})
  target_link_libraries(${name} PRIVATE ilc::timing ilc_synthetic_plant ilc_warnings)
  if(ARGN)
    target_compile_options(${name} PRIVATE ${ARGN})
  endif()
endfunction()
ilc_determinism_program(ilc-determinism)
ilc_determinism_program(ilc-determinism-O0 -O0 -UNDEBUG)  # Debug-like: no optimisation, asserts on
ilc_determinism_program(ilc-determinism-O2 -O2)

# Per-step instruction counts: needs valgrind's client-request header.
include(CheckIncludeFileCXX)
check_include_file_cxx(valgrind/callgrind.h ILC_HAVE_CALLGRIND_H)
if(ILC_HAVE_CALLGRIND_H)
  add_executable(ilc-step-cost step_cost/step_cost_main.cpp)
  target_link_libraries(ilc-step-cost PRIVATE ilc::timing ilc_synthetic_plant ilc_warnings)
  # Resolve every symbol at load time: no lazy PLT binding inside a measured call.
  target_link_options(ilc-step-cost PRIVATE -Wl,-z,now)
else()
  message(STATUS "valgrind/callgrind.h not found (Debian package valgrind): ilc-step-cost is not built")
endif()

add_executable(ilc-timing-bench timing_bench/timing_bench_main.cpp)
target_link_libraries(ilc-timing-bench PRIVATE ilc::timing ilc_synthetic_plant ilc_warnings)
