# Bare-metal compile check, used by cross_core_headers_cortex_m4/_m7 (core/include/ilc/core)
# and timing_loop_headers_cortex_m4 (core/include/ilc/loop): every header under HEADER_DIR
# must compile on its own for a Cortex-M target with the project's flags, and the
# instantiation TU must compile without referencing the heap, the exception runtime or
# libatomic (and, if REQUIRED_SYMBOL is given, must really contain that symbol, so the
# check cannot pass on an object the optimiser emptied).
#   cmake -DSOURCE_DIR=... -DWORK_DIR=... -DCXX=arm-none-eabi-g++ -DNM=arm-none-eabi-nm
#         -DEIGEN_INCLUDE_DIR=... -DHEADER_DIR=ilc/core -DINSTANTIATION_TU=... -DCPU_FLAGS="..."
#         [-DREQUIRED_SYMBOL=name] [-DINCLUDE_ROOT=hal/include] [-DEXTRA_INCLUDE_ROOTS=core/include;...]
#         [-DEXCLUDE_REGEX=...] -P compile_bare_metal_headers.cmake
# INCLUDE_ROOT (default core/include) is where HEADER_DIR lies; EXTRA_INCLUDE_ROOTS are
# further include directories relative to SOURCE_DIR; headers matching EXCLUDE_REGEX (the
# hosted ones) are skipped.
# The headers are globbed when the test runs, so a new header is covered without editing this.
# Flags: the toolchain file's CPU flags (passed in, as in toolchain/arm-none-eabi-*.cmake),
# -fno-exceptions -fno-rtti, the ilc_eigen_config defines and -ffp-contract=off, the project's
# warning set as errors, -O2 (some warnings need the optimiser).
foreach(var SOURCE_DIR WORK_DIR CXX NM EIGEN_INCLUDE_DIR HEADER_DIR INSTANTIATION_TU CPU_FLAGS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "compile_bare_metal_headers.cmake: -D${var}=... is required")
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
if(NOT DEFINED INCLUDE_ROOT)
  set(INCLUDE_ROOT core/include)
endif()
list(APPEND flags "-I${SOURCE_DIR}/${INCLUDE_ROOT}")
foreach(root IN LISTS EXTRA_INCLUDE_ROOTS)
  list(APPEND flags "-I${SOURCE_DIR}/${root}")
endforeach()

file(GLOB headers RELATIVE "${SOURCE_DIR}/${INCLUDE_ROOT}" "${SOURCE_DIR}/${INCLUDE_ROOT}/${HEADER_DIR}/*.hpp")
if(DEFINED EXCLUDE_REGEX)
  list(FILTER headers EXCLUDE REGEX "${EXCLUDE_REGEX}")
endif()
list(SORT headers)
list(LENGTH headers count)
if(count EQUAL 0)
  message(FATAL_ERROR "no headers found under ${SOURCE_DIR}/${INCLUDE_ROOT}/${HEADER_DIR}")
endif()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(failed "")
foreach(header IN LISTS headers)
  string(MAKE_C_IDENTIFIER "${header}" stem)
  set(tu "${WORK_DIR}/${stem}.cpp")
  # Included twice: the second inclusion must be a no-op (#pragma once / guards).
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

get_filename_component(tu_name "${INSTANTIATION_TU}" NAME)
set(obj "${WORK_DIR}/${tu_name}.o")
execute_process(COMMAND "${CXX}" ${flags} -c "${INSTANTIATION_TU}" -o "${obj}"
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(status EQUAL 0)
  execute_process(COMMAND "${NM}" "${obj}" RESULT_VARIABLE nm_status OUTPUT_VARIABLE symbols)
  string(REGEX MATCHALL "[ \t](malloc|free|calloc|realloc|_sbrk|_Zn[wa][A-Za-z0-9_]*|_Zd[la][A-Za-z0-9_]*|__cxa_allocate_exception|__cxa_throw|__atomic_[a-z_0-9]*)\n"
         heap "${symbols}")
  set(has_entry 0)
  if(DEFINED REQUIRED_SYMBOL)
    string(FIND "${symbols}" "${REQUIRED_SYMBOL}" has_entry)
  endif()
  if(NOT nm_status EQUAL 0 OR heap OR has_entry EQUAL -1)
    message(STATUS "FAIL ${tu_name}: heap/exception/libatomic references '${heap}' (required symbol found at: ${has_entry})")
    list(APPEND failed "${tu_name} (symbols)")
  else()
    message(STATUS "ok   ${tu_name} (no heap, exception or libatomic symbols)")
  endif()
else()
  message(STATUS "FAIL ${tu_name}\n${out}")
  list(APPEND failed "${tu_name}")
endif()

if(failed)
  message(FATAL_ERROR "failed for ${CPU_FLAGS}: ${failed}")
endif()
message(STATUS "${count} headers of ${HEADER_DIR} and ${tu_name} compile for ${CPU_FLAGS}")
