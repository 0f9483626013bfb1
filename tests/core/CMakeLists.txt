# Unit and property tests of core/.
function(ilc_core_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ilc::core ilc_warnings GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} TEST_PREFIX "core." PROPERTIES LABELS "core" DISCOVERY_TIMEOUT 60)
endfunction()

ilc_core_test(test_core_laws test_deadzone.cpp test_kernels.cpp test_projection.cpp test_learning_laws.cpp
              test_least_norm_solver.cpp test_row_kernels.cpp)
ilc_core_test(test_core_controller test_controller_api.cpp test_segmented_training.cpp test_sizes.cpp
              test_model_data.cpp test_jacobian_prior.cpp test_two_camera.cpp)
ilc_core_test(test_core_convergence test_convergence.cpp)
ilc_core_test(test_core_broyden test_broyden.cpp)
ilc_core_test(test_core_determinism test_determinism.cpp)
ilc_core_test(test_core_persistence test_crc32_byte_stream.cpp test_learned_state_codec.cpp)

# The no-heap proof (see ilc_no_heap_test in tests/CMakeLists.txt).
ilc_no_heap_test(test_core_no_heap test_no_heap.cpp)
target_link_libraries(test_core_no_heap PRIVATE ilc::core)
target_include_directories(test_core_no_heap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(test_core_no_heap TEST_PREFIX "core." PROPERTIES LABELS "core" DISCOVERY_TIMEOUT 60)
ilc_core_test(test_core_real_cell test_learning_lead.cpp test_learning_signal.cpp
              test_decreasing_gains.cpp test_desired_velocity.cpp)
# The learning options that average measurement noise (df6418d): the zero-phase low-pass, the
# trial filter, the joint-space signal, the one-step-ahead correction's scale, and the hashes
# and bits they keep.
ilc_core_test(test_core_noise_options test_zero_phase_lowpass.cpp test_trial_filter.cpp test_joint_space_signal.cpp
              test_one_step_ahead_correction.cpp test_params_hash.cpp)
