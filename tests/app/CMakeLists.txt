# app/: the application. test_app links ilc_app only (no simulator): the
# trajectory, and the runner trained over the bus against a cell that is not
# the simulator. test_app_simulated: the application on sim/'s cells.
if(NOT TARGET ilc_app)
  return()
endif()
add_executable(test_app test_trajectory.cpp test_real_cell_run.cpp)
target_link_libraries(test_app PRIVATE ilc_app ilc_warnings GTest::gtest_main)
target_compile_definitions(test_app PRIVATE ILC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_app TEST_PREFIX "app." PROPERTIES LABELS "app" DISCOVERY_TIMEOUT 60)

if(TARGET ilc_app_simulated)
  add_executable(test_app_simulated test_simulated_run.cpp)
  target_link_libraries(test_app_simulated PRIVATE ilc_app_simulated ilc_warnings GTest::gtest_main)
  gtest_discover_tests(test_app_simulated TEST_PREFIX "app." PROPERTIES LABELS "app" DISCOVERY_TIMEOUT 60)
endif()
