# Unit and property tests of core/.
function(ilc_core_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ilc::core ilc_warnings GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} PROPERTIES LABELS "core" DISCOVERY_TIMEOUT 60)
endfunction()

ilc_core_test(test_core_laws test_deadzone.cpp test_kernels.cpp test_projection.cpp test_learning_laws.cpp
              test_least_norm_solver.cpp)
ilc_core_test(test_core_controller test_controller_api.cpp test_segmented_training.cpp test_sizes.cpp)
ilc_core_test(test_core_convergence test_convergence.cpp)
ilc_core_test(test_core_broyden test_broyden.cpp)
ilc_core_test(test_core_determinism test_determinism.cpp)

# The no-heap proof must be built WITHOUT NDEBUG: Eigen's malloc guard goes
# through eigen_assert, which NDEBUG silently disables (the test also proves
# that the guard fires). malloc/calloc/realloc/free are wrapped at link time
# so that any call from the controller code is counted.
add_executable(test_core_no_heap test_no_heap.cpp)
target_link_libraries(test_core_no_heap PRIVATE ilc::core ilc_warnings GTest::gtest_main)
target_include_directories(test_core_no_heap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_core_no_heap PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(test_core_no_heap PRIVATE -UNDEBUG)
target_link_options(test_core_no_heap PRIVATE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free -Wl,--wrap=aligned_alloc -Wl,--wrap=posix_memalign)
gtest_discover_tests(test_core_no_heap PROPERTIES LABELS "core" DISCOVERY_TIMEOUT 60)
