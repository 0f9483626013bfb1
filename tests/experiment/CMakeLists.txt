# The paper's experiment: configuration handling, the qualitative claims
# (regression), and the output files a user reads (CSV headers, SVG plots).
if(NOT TARGET ilc_app_simulated)
  return()
endif()
add_executable(test_experiment test_command_line.cpp test_experiment_config.cpp test_experiment_claims.cpp test_experiment_scenario.cpp
               test_output_directory.cpp test_teach_files.cpp)
target_link_libraries(test_experiment PRIVATE ilc_app_simulated ilc_warnings GTest::gtest_main)
target_compile_definitions(test_experiment PRIVATE ILC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_experiment TEST_PREFIX "experiment." PROPERTIES LABELS "experiment" DISCOVERY_TIMEOUT 60)

# The same claims over the CANopen master and the in-process loopback cell (what tools/demo runs).
add_executable(test_experiment_bus test_experiment_claims_bus.cpp test_experiment_scenario_bus.cpp
               test_teach_bus.cpp)
target_link_libraries(test_experiment_bus PRIVATE ilc_app_simulated ilc_warnings GTest::gtest_main)
target_compile_definitions(test_experiment_bus PRIVATE ILC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_experiment_bus TEST_PREFIX "experiment." PROPERTIES LABELS "experiment" DISCOVERY_TIMEOUT 60)

# The real cell: whole runs with the probe and 25 trials, about a minute here (label slow:
# tools/test runs them, --fast does not).
add_executable(test_experiment_real_cell test_experiment_real_cell.cpp)
target_link_libraries(test_experiment_real_cell PRIVATE ilc_app_simulated ilc_warnings GTest::gtest_main)
target_compile_definitions(test_experiment_real_cell PRIVATE ILC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_experiment_real_cell TEST_PREFIX "experiment." PROPERTIES LABELS "experiment;slow" DISCOVERY_TIMEOUT 60)

# --state: the experiment library's save path under SIGKILL, and its refusals.
if(NOT CMAKE_CROSSCOMPILING)
  add_executable(test_experiment_state test_learned_state_file.cpp)
  target_link_libraries(test_experiment_state PRIVATE ilc_app_simulated ilc_warnings GTest::gtest_main)
  gtest_discover_tests(test_experiment_state TEST_PREFIX "experiment." PROPERTIES LABELS "experiment" DISCOVERY_TIMEOUT 60)
endif()

find_package(Python3 REQUIRED COMPONENTS Interpreter)
# In a cross build (aarch64 under qemu-user) the demo runs through the emulator.
string(JOIN " " _ilc_emulator ${CMAKE_CROSSCOMPILING_EMULATOR})
add_test(NAME experiment_outputs_csv_and_plots
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.py
          --emulator "${_ilc_emulator}"
          --demo $<TARGET_FILE:ilc-demo> --plot ${PROJECT_SOURCE_DIR}/tools/plot-demo
          --config ${PROJECT_SOURCE_DIR}/tools/experiment/improved.conf
          --work ${CMAKE_CURRENT_BINARY_DIR}/outputs)
set_tests_properties(experiment_outputs_csv_and_plots PROPERTIES LABELS "experiment" TIMEOUT 300)

# ilc-scenario: deterministic, prefix-stable suites of valid teachers that ilc-demo runs.
add_test(NAME experiment_scenario_suites
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_scenario.sh $<TARGET_FILE:ilc-scenario> $<TARGET_FILE:ilc-demo>
          ${CMAKE_CURRENT_BINARY_DIR}/scenario ${CMAKE_CROSSCOMPILING_EMULATOR})
set_tests_properties(experiment_scenario_suites PROPERTIES LABELS "experiment" TIMEOUT 120)
# Results and logs are safe: a full file system, a log on /dev/full, two runs on
# one directory, SIGTERM/SIGINT mid-run, a directory as --config (check_run_safety.sh).
if(TARGET ilc-log-check AND NOT CMAKE_CROSSCOMPILING)
  set(_ilc_train_arg "")
  if(TARGET ilc-train)
    set(_ilc_train_arg $<TARGET_FILE:ilc-train>)
  endif()
  add_test(NAME experiment_run_safety
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_run_safety.sh $<TARGET_FILE:ilc-demo> $<TARGET_FILE:ilc-log-check>
            ${CMAKE_CURRENT_BINARY_DIR}/run_safety ${_ilc_train_arg})
  set_tests_properties(experiment_run_safety PROPERTIES LABELS "experiment" TIMEOUT 300)
endif()

# tools/study: the sweep's tables and plots, the suite's table and per-teacher CSV.
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME experiment_study_outputs
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_study.py ${PROJECT_SOURCE_DIR}/tools/study
            $<TARGET_FILE_DIR:ilc-demo> ${CMAKE_CURRENT_BINARY_DIR}/study)
  set_tests_properties(experiment_study_outputs PROPERTIES LABELS "experiment;slow" TIMEOUT 300)
endif()

# --probe FILE: measure, write, train; reuse with --bounds; refusals; a probe
# that cannot keep a limit; ilc-train over the loopback cell (check_probe_cli.sh).
if(NOT CMAKE_CROSSCOMPILING)
  set(_ilc_train_arg "")
  if(TARGET ilc-train)
    set(_ilc_train_arg $<TARGET_FILE:ilc-train>)
  endif()
  add_test(NAME experiment_probe_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_probe_cli.sh $<TARGET_FILE:ilc-demo>
            ${PROJECT_SOURCE_DIR}/tools/experiment/real-cell.conf ${CMAKE_CURRENT_BINARY_DIR}/probe_cli ${_ilc_train_arg})
  set_tests_properties(experiment_probe_cli PROPERTIES LABELS "experiment" TIMEOUT 300)
endif()

# ilc-demo --state over the in-process bus with improved.conf (check_state_resume.sh):
# the issue's 10 trials then a resume for 15 more == 25 trials in one run (state
# bytes, table hash, ILC rows of trials.csv), and damaged, foreign or unwritable
# state files refused; with ilc-train, its --loopback resume too. About 15 s
# (the 50 trials take 2-4 s): not slow.
if(NOT CMAKE_CROSSCOMPILING)
  set(_ilc_train_arg "")
  if(TARGET ilc-train)
    set(_ilc_train_arg $<TARGET_FILE:ilc-train>)
  endif()
  add_test(NAME experiment_state_resume_10_15
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_state_resume.sh $<TARGET_FILE:ilc-demo>
            ${PROJECT_SOURCE_DIR}/tools/experiment/improved.conf ${CMAKE_CURRENT_BINARY_DIR}/state_10_15 10 15
            --refusals ${_ilc_train_arg})
  set_tests_properties(experiment_state_resume_10_15 PROPERTIES LABELS "experiment" TIMEOUT 300)
endif()
