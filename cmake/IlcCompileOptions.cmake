# Compile settings shared by every target of the project.
#
# ilc_eigen_config (exported as ilc::eigen_config) is the ONE place where the
# EIGEN_* macros and the floating-point settings are chosen. Every target that
# includes Eigen links it, so all translation units agree on Eigen's ABI
# (alignment) and on the arithmetic that makes results bit-identical:
#   -ffp-contract=off      no fused multiply-add behind our back (GCC fuses on
#                          aarch64 and Cortex-M by default, not on x86-64);
#   EIGEN_DONT_VECTORIZE   scalar code paths everywhere, so reductions run in the
#                          same order on SSE, NEON and Cortex-M (Eigen's NEON
#                          pmadd uses fused vfmaq, which -ffp-contract cannot undo);
#   EIGEN_MAX_ALIGN_BYTES=0 / EIGEN_MAX_STATIC_ALIGN_BYTES=0  no over-alignment:
#                          fixed tables are plain arrays, identical on every target;
#   EIGEN_MPL2_ONLY        keep the licence clean.
# No -ffast-math anywhere (checked below).
add_library(ilc_eigen_config INTERFACE)
add_library(ilc::eigen_config ALIAS ilc_eigen_config)
set_target_properties(ilc_eigen_config PROPERTIES EXPORT_NAME eigen_config)
target_link_libraries(ilc_eigen_config INTERFACE Eigen3::Eigen)
target_compile_definitions(ilc_eigen_config INTERFACE
  EIGEN_DONT_VECTORIZE
  EIGEN_MAX_ALIGN_BYTES=0
  EIGEN_MAX_STATIC_ALIGN_BYTES=0
  EIGEN_MPL2_ONLY
  ILC_EIGEN_CONFIGURED=1)
target_compile_options(ilc_eigen_config INTERFACE
  $<$<OR:$<CXX_COMPILER_ID:GNU>,$<CXX_COMPILER_ID:Clang>>:-ffp-contract=off>)
target_compile_features(ilc_eigen_config INTERFACE cxx_std_20)

foreach(flags CMAKE_CXX_FLAGS CMAKE_CXX_FLAGS_RELEASE CMAKE_CXX_FLAGS_RELWITHDEBINFO CMAKE_CXX_FLAGS_DEBUG)
  if("${${flags}}" MATCHES "fast-math|-Ofast")
    message(FATAL_ERROR "${flags} contains -ffast-math/-Ofast, which breaks the determinism guarantees of ilc-servo")
  endif()
endforeach()

# Warnings for the project's own targets (not exported).
add_library(ilc_warnings INTERFACE)
target_compile_options(ilc_warnings INTERFACE
  $<$<OR:$<CXX_COMPILER_ID:GNU>,$<CXX_COMPILER_ID:Clang>>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)

if(ILC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The fuzz preset (tests/fuzz): everything it builds is instrumented for
# libFuzzer's coverage and checked by ASan/UBSan (UB aborts, so the fuzzer sees
# it); the fuzz executables link the fuzzer runtime themselves.
if(ILC_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ILC_BUILD_FUZZERS needs clang (libFuzzer); use the fuzz preset (CMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
