# tools/timing: the Linux side of the deterministic cycle loop and the
# determinism / step-cost / timing programs.
#   ilc_timing (ilc::timing)  static library: CLOCK_MONOTONIC clock with absolute
#                             clock_nanosleep, real-time set-up (mlockall, SCHED_FIFO,
#                             affinity) with reports, the log-ring drain thread, and the
#                             synthetic paper-sized plant + controller set-up (headers)
#   ilc-determinism           fixed scenario -> hashes of commands, tables, Broyden
#   ilc-determinism-O0/-O2    the same source at -O0 (asserts on) and -O2 (the determinism tests
#                             compare their reports with the build type's binary)
#   ilc-step-cost             per-step instruction counts under callgrind
#                             (step_cost_report.py runs valgrind and checks the spread)
#   ilc-timing-bench          100k cycles at 1 ms on the host (tools/timing-bench)
# The no-heap, OS-independent loop parts are header-only in core/include/ilc/loop/.
find_package(Threads REQUIRED)

add_library(ilc_timing STATIC src/monotonic_clock.cpp src/realtime_setup.cpp)
add_library(ilc::timing ALIAS ilc_timing)
target_include_directories(ilc_timing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ilc_timing PUBLIC ilc::core Threads::Threads PRIVATE ilc_warnings)

# The determinism program, once per optimisation level. Flags come last on the
# command line, so the per-target -O wins over CMAKE_CXX_FLAGS_<CONFIG>.
set(_ilc_determinism_sources determinism/determinism_scenario.cpp determinism/determinism_main.cpp)
function(ilc_determinism_program name)
  add_executable(${name} ${_ilc_determinism_sources})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/determinism)
  target_link_libraries(${name} PRIVATE ilc::timing ilc_warnings)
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
  target_link_libraries(ilc-step-cost PRIVATE ilc::timing ilc_warnings)
  # Resolve every symbol at load time: no lazy PLT binding inside a measured call.
  target_link_options(ilc-step-cost PRIVATE -Wl,-z,now)
else()
  message(STATUS "valgrind/callgrind.h not found (Debian package valgrind): ilc-step-cost is not built")
endif()

add_executable(ilc-timing-bench timing_bench/timing_bench_main.cpp)
target_link_libraries(ilc-timing-bench PRIVATE ilc::timing ilc_warnings)
