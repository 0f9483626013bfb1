# app/: the application - the paper's experiment on a cell (configuration,
# the trial runner, result files, learned state, teach and bounds files, the
# probe run) that ilc-demo, ilc-train, ilc-sim and ilc-scenario share.
if(NOT ILC_HOSTED OR NOT TARGET ilc_sim)
  return()
endif()

add_library(ilc_experiment STATIC
  src/experiment_config.cpp
  src/command_line.cpp
  src/experiment_options.cpp
  src/experiment_runner.cpp
  src/experiment_session.cpp
  src/learned_state_file.cpp
  src/output_directory.cpp
  src/results_writer.cpp
  src/stop_signal.cpp
  src/numeric_csv.cpp
  src/teach_geometry.cpp
  src/demonstration_file.cpp
  src/bounds_file.cpp
  src/training_inputs.cpp
  src/demonstration_recorder.cpp
  src/jacobian_probe_run.cpp)
add_library(ilc::experiment ALIAS ilc_experiment)
target_include_directories(ilc_experiment PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(ilc_experiment PUBLIC ilc_sim ilc::core PRIVATE ilc::storage ilc_warnings)
