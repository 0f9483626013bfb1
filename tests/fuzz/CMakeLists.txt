# libFuzzer targets: the parsers of untrusted input and the controllers' API.
#
# This directory has two roles, and every target is one line below:
#   ilc_fuzz_target(NAME SOURCES... [LIBS ...] [INCLUDES ...])
# - In the fuzz preset (ILC_BUILD_FUZZERS=ON, clang): builds the executable
#   ilc_fuzz_NAME with -fsanitize=fuzzer,address,undefined.
# - In an ordinary build (ILC_BUILD_TESTS): registers the CTest runs, label
#   "fuzz", when clang++ can link a libFuzzer program: fuzz.build configures and
#   builds the fuzz preset (build/fuzz), then fuzz.NAME runs the target for
#   ILC_FUZZ_SECONDS from its checked-in seeds (corpus/NAME/; what the run
#   finds goes to build/fuzz/work/NAME/corpus). A crash, a sanitizer report or a
#   broken invariant fails the test; the input is kept in
#   build/fuzz/work/NAME/artifacts/ (replay: ilc_fuzz_NAME FILE).
set(ILC_FUZZ_SECONDS 25 CACHE STRING "seconds each fuzz target runs in its CTest test")

if(ILC_BUILD_FUZZERS)
  function(ilc_fuzz_target name)
    cmake_parse_arguments(F "" "" "SOURCES;LIBS;INCLUDES" ${ARGN})
    add_executable(ilc_fuzz_${name} ${F_SOURCES})
    target_link_libraries(ilc_fuzz_${name} PRIVATE ${F_LIBS} ilc_warnings)
    target_include_directories(ilc_fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${F_INCLUDES})
    target_link_options(ilc_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endfunction()
else()
  if(CMAKE_CROSSCOMPILING)
    return()
  endif()
  # Can clang++ build a libFuzzer program here (clang and its runtime, Debian
  # packages clang and libclang-rt-dev, tools/packages.txt)?
  if(NOT DEFINED ILC_FUZZ_TOOLCHAIN_OK)
    find_program(ILC_CLANGXX clang++)
    set(_ok OFF)
    if(ILC_CLANGXX)
      set(_probe ${CMAKE_CURRENT_BINARY_DIR}/libfuzzer_probe)
      file(WRITE ${_probe}.cpp "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
      execute_process(COMMAND ${ILC_CLANGXX} -fsanitize=fuzzer,address,undefined ${_probe}.cpp -o ${_probe}
                      RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
      if(_rc EQUAL 0)
        set(_ok ON)
      endif()
    endif()
    set(ILC_FUZZ_TOOLCHAIN_OK ${_ok} CACHE INTERNAL "clang++ links -fsanitize=fuzzer")
  endif()
  if(NOT ILC_FUZZ_TOOLCHAIN_OK)
    message(STATUS "fuzz tests: no clang++ with libFuzzer (install clang and libclang-rt-dev: tools/ensure-deps)")
    return()
  endif()
  set(_ilc_fuzz_bin ${PROJECT_SOURCE_DIR}/build/fuzz/tests/fuzz)
  add_test(NAME fuzz.build
    COMMAND sh -c "${CMAKE_COMMAND} --preset fuzz > /dev/null && ${CMAKE_COMMAND} --build --preset fuzz -j 2"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(fuzz.build PROPERTIES LABELS "fuzz" FIXTURES_SETUP ilc_fuzzers TIMEOUT 1200 PROCESSORS 2)
  function(ilc_fuzz_target name)
    add_test(NAME fuzz.${name}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh ${_ilc_fuzz_bin}/ilc_fuzz_${name}
              ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${PROJECT_SOURCE_DIR}/build/fuzz/work/${name}
              ${ILC_FUZZ_SECONDS})
    math(EXPR _timeout "${ILC_FUZZ_SECONDS} + 120")
    set_tests_properties(fuzz.${name} PROPERTIES LABELS "fuzz" FIXTURES_REQUIRED ilc_fuzzers TIMEOUT ${_timeout})
  endfunction()
endif()

# --- the targets ----------------------------------------------------------------
ilc_fuzz_target(candump_reader SOURCES fuzz_candump_reader.cpp LIBS ilc::hal)
ilc_fuzz_target(hal_frames SOURCES fuzz_hal_frames.cpp LIBS ilc::hal)
ilc_fuzz_target(experiment_config SOURCES fuzz_experiment_config.cpp LIBS ilc_app)
ilc_fuzz_target(ilc_controller SOURCES fuzz_ilc_controller.cpp LIBS ilc::core)
ilc_fuzz_target(broyden_controller SOURCES fuzz_broyden_controller.cpp LIBS ilc::core)
ilc_fuzz_target(demonstration_file SOURCES fuzz_demonstration_file.cpp LIBS ilc_app)
ilc_fuzz_target(bounds_file SOURCES fuzz_bounds_file.cpp LIBS ilc_app)
ilc_fuzz_target(learned_state SOURCES fuzz_learned_state.cpp LIBS ilc::core)
ilc_fuzz_target(sdo_server SOURCES fuzz_sdo_server.cpp LIBS ilc::hal)
ilc_fuzz_target(sdo_client SOURCES fuzz_sdo_client.cpp LIBS ilc::hal)
ilc_fuzz_target(sdo_request_queue SOURCES fuzz_sdo_request_queue.cpp LIBS ilc::hal)
ilc_fuzz_target(cell_file SOURCES fuzz_cell_file.cpp LIBS ilc::hal)
