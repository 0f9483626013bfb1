# app/: the application. test_app links ilc_app only (no simulator): the
# trajectory, and the runner trained over the bus against a cell that is not
# the simulator. test_app_simulated: the application on sim/'s cells.
if(NOT TARGET ilc_app)
  return()
endif()
add_executable(test_app test_trajectory.cpp test_real_cell_run.cpp test_two_camera_files.cpp)
target_link_libraries(test_app PRIVATE ilc_app ilc_warnings GTest::gtest_main)
target_compile_definitions(test_app PRIVATE ILC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_app TEST_PREFIX "app." PROPERTIES LABELS "app" DISCOVERY_TIMEOUT 60)

if(TARGET ilc_app_simulated)
  add_executable(test_app_simulated test_simulated_run.cpp test_two_camera_run.cpp)
target_include_directories(test_app_simulated PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(test_app_simulated PRIVATE ilc_app_simulated ilc_warnings GTest::gtest_main)
  target_compile_definitions(test_app_simulated PRIVATE ILC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_app_simulated TEST_PREFIX "app." PROPERTIES LABELS "app" DISCOVERY_TIMEOUT 60)
endif()

# The application's trial loop ran against a cell that is not the simulator:
# test_app holds no symbol of ilc::sim (and links no sim/ library), and it
# does hold the runner.
find_program(ILC_NM nm)
if(ILC_NM AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME app.test_app_has_no_simulator
    COMMAND bash -c "! '${ILC_NM}' -C \"$1\" | grep -q 'ilc::sim::' && '${ILC_NM}' -C \"$1\" | grep -q 'ilc::experiment::BasicExperimentRunner<8>::'"
            check $<TARGET_FILE:test_app>)
  set_tests_properties(app.test_app_has_no_simulator PROPERTIES LABELS "app")
endif()
