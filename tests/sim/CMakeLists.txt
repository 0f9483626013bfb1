# Tests of sim/ (the simulated arm, camera, drives and demonstration).
# CTest names are prefixed "sim." so `ctest -R sim` selects exactly these.
set(_ilc_sim_tests
  arm_kinematics
  pinhole_camera
  image_jacobian
  prng
  joint_drives
  camera_sampler
  demonstration
  teacher_csv
  random_teacher
  world
  two_cameras
  oracle_tracking
  scenario_figures
  simulated_cell)
foreach(name IN LISTS _ilc_sim_tests)
  add_executable(test_sim_${name} test_sim_${name}.cpp)
  target_link_libraries(test_sim_${name} PRIVATE ilc::sim GTest::gtest_main ilc_warnings)
  # PRE_TEST: list the tests when CTest runs, not at build time (works under
  # a cross-compiling emulator too).
  gtest_discover_tests(test_sim_${name} TEST_PREFIX "sim." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS sim)
endforeach()
