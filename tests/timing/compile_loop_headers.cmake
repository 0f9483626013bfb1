# loop_headers_cortex_m4: the cycle-loop headers (core/include/ilc/loop/*.hpp) are
# bare-metal code. Each must compile on its own for Cortex-M4F with the project's flags
# (-fno-exceptions -fno-rtti, the ilc_eigen_config defines, warnings as errors), and the
# instantiation TU (loop_cortex_m_instantiation.cpp: executor with clock and external
# triggers, both rings, the float controller as the update) must not reference the heap
# or the exception runtime.
#   cmake -DSOURCE_DIR=<project> -DWORK_DIR=<dir> -DCXX=arm-none-eabi-g++ -DNM=arm-none-eabi-nm
#         -DEIGEN_INCLUDE_DIR=/usr/include/eigen3 -DINSTANTIATION_TU=<file>
#         "-DCPU_FLAGS=-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
#         -P compile_loop_headers.cmake
# The headers are globbed when the test runs: a new loop header is covered without editing this.
foreach(var SOURCE_DIR WORK_DIR CXX NM EIGEN_INCLUDE_DIR INSTANTIATION_TU CPU_FLAGS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "compile_loop_headers.cmake: -D${var}=... is required")
  endif()
endforeach()

separate_arguments(cpu_flags UNIX_COMMAND "${CPU_FLAGS}")
set(flags
  ${cpu_flags}
  -fno-exceptions -fno-rtti -std=c++20 -O2 -ffp-contract=off
  -DEIGEN_DONT_VECTORIZE -DEIGEN_MAX_ALIGN_BYTES=0 -DEIGEN_MAX_STATIC_ALIGN_BYTES=0
  -DEIGEN_MPL2_ONLY -DILC_EIGEN_CONFIGURED=1
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror
  "-I${SOURCE_DIR}/core/include" -isystem "${EIGEN_INCLUDE_DIR}")

file(GLOB headers RELATIVE "${SOURCE_DIR}/core/include" "${SOURCE_DIR}/core/include/ilc/loop/*.hpp")
list(SORT headers)
list(LENGTH headers count)
if(count EQUAL 0)
  message(FATAL_ERROR "no headers found under ${SOURCE_DIR}/core/include/ilc/loop")
endif()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(failed "")
foreach(header IN LISTS headers)
  string(MAKE_C_IDENTIFIER "${header}" stem)
  set(tu "${WORK_DIR}/${stem}.cpp")
  file(WRITE "${tu}" "#include <${header}>\n#include <${header}>\n")
  execute_process(COMMAND "${CXX}" ${flags} -c "${tu}" -o "${WORK_DIR}/${stem}.o"
                  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(status EQUAL 0)
    message(STATUS "ok   ${header}")
  else()
    message(STATUS "FAIL ${header}\n${out}")
    list(APPEND failed "${header}")
  endif()
endforeach()

set(obj "${WORK_DIR}/loop_cortex_m_instantiation.o")
execute_process(COMMAND "${CXX}" ${flags} -c "${INSTANTIATION_TU}" -o "${obj}"
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(status EQUAL 0)
  execute_process(COMMAND "${NM}" "${obj}" RESULT_VARIABLE nm_status OUTPUT_VARIABLE symbols)
  # The executor must really be in the object (not optimised away).
  string(FIND "${symbols}" "fw_run_clock_trial" has_entry)
  string(REGEX MATCHALL "[ \t](malloc|free|calloc|realloc|_sbrk|_Zn[wa][A-Za-z0-9_]*|_Zd[la][A-Za-z0-9_]*|__cxa_allocate_exception|__cxa_throw|__atomic_[a-z_0-9]*)\n"
         heap "${symbols}")
  if(NOT nm_status EQUAL 0 OR heap OR has_entry EQUAL -1)
    message(STATUS "FAIL instantiation: heap/exception/libatomic references '${heap}' (entry points found: ${has_entry})")
    list(APPEND failed "loop_cortex_m_instantiation.cpp (symbols)")
  else()
    message(STATUS "ok   loop_cortex_m_instantiation.cpp (no heap, exception or libatomic symbols)")
  endif()
else()
  message(STATUS "FAIL loop_cortex_m_instantiation.cpp\n${out}")
  list(APPEND failed "loop_cortex_m_instantiation.cpp")
endif()

if(failed)
  message(FATAL_ERROR "failed for ${CPU_FLAGS}: ${failed}")
endif()
message(STATUS "${count} loop headers and the loop instantiations compile for ${CPU_FLAGS}")
