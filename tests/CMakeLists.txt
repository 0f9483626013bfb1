# Each test area owns its subdirectory. An area is added when its directory
# exists and the part it tests is built (hal/sim/tools tests need those parts).
# GoogleTest: the installed package serves native builds. A cross build (the aarch64 preset)
# cannot link the build machine's x86-64 libgtest, and its toolchain file searches the target
# tree only, so there GoogleTest is built for the target from Debian's sources (package
# googletest, /usr/src/googletest).
find_package(GTest QUIET)
if(NOT GTest_FOUND)
  set(ILC_GOOGLETEST_SOURCE_DIR "/usr/src/googletest" CACHE PATH
      "GoogleTest sources, built when no GTest package for the target is found")
  if(NOT EXISTS "${ILC_GOOGLETEST_SOURCE_DIR}/CMakeLists.txt")
    message(FATAL_ERROR "No GTest package for ${CMAKE_SYSTEM_PROCESSOR} and no GoogleTest sources in "
                        "${ILC_GOOGLETEST_SOURCE_DIR} (install googletest or set ILC_GOOGLETEST_SOURCE_DIR)")
  endif()
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  add_subdirectory("${ILC_GOOGLETEST_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/_deps/googletest" EXCLUDE_FROM_ALL SYSTEM)
  foreach(lib gtest gtest_main gmock gmock_main)
    if(NOT TARGET GTest::${lib})  # GoogleTest >= 1.11 defines these aliases itself
      add_library(GTest::${lib} ALIAS ${lib})
    endif()
  endforeach()
endif()
include(GoogleTest)
# No-heap test binaries: tests/support/allocation_counter.cpp replaces every
# global operator new/delete form and wraps the malloc family at link time;
# built WITHOUT NDEBUG because Eigen's EIGEN_RUNTIME_NO_MALLOC guard is an
# eigen_assert (the tests also prove that the guard fires).
function(ilc_no_heap_test name)
  add_executable(${name} ${ARGN} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support/allocation_counter.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  target_link_libraries(${name} PRIVATE ilc::eigen_config ilc_warnings GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(${name} PRIVATE -UNDEBUG)
  target_link_options(${name} PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free
                      -Wl,--wrap=aligned_alloc -Wl,--wrap=posix_memalign)
endfunction()

set(_ilc_area_needs_hal hal canopen hil)
set(_ilc_area_needs_sim sim canopen experiment train)
foreach(area core probe hal canopen sim app experiment train install cross firmware hil loop fuzz)
  if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt")
    continue()
  endif()
  if(area IN_LIST _ilc_area_needs_hal AND NOT ILC_BUILD_HAL)
    continue()
  endif()
  if(area IN_LIST _ilc_area_needs_sim AND NOT ILC_BUILD_SIM)
    continue()
  endif()
  add_subdirectory(${area})
endforeach()
