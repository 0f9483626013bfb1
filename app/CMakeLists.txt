# app/: the application - the paper's experiment on a cell, simulated or real.
#
#   ilc_app (ilc::app)          the application: configuration, the trial runner over
#                               any cell (ExperimentRunner), result files, learned
#                               state, teach and bounds files, the probe run. Links
#                               core and hal, not the simulator: a run on a real cell
#                               trains on a plain Trajectory and has no ground truth.
#   ilc_app_simulated           the application on sim/'s cells: the world from the
#   (ilc::app_simulated)        configuration, the simulator's recording as the
#                               trajectory, the ground truth the Cartesian figures
#                               come from (include/ilc/experiment/simulated/).
# Hosted only (heap, exceptions, files).
if(NOT ILC_HOSTED)
  return()
endif()

add_library(ilc_app STATIC
  src/trajectory.cpp
  src/teach_geometry.cpp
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
  src/demonstration_file.cpp
  src/bounds_file.cpp
  src/training_inputs.cpp
  src/demonstration_recorder.cpp
  src/jacobian_probe_run.cpp)
add_library(ilc::app ALIAS ilc_app)
target_include_directories(ilc_app PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(ilc_app PUBLIC ilc::core ilc::hal PRIVATE ilc::storage ilc_warnings)

if(NOT TARGET ilc_sim)
  return()
endif()
add_library(ilc_app_simulated STATIC
  src/simulated/simulated_run.cpp
  src/simulated/simulated_cells.cpp)
add_library(ilc::app_simulated ALIAS ilc_app_simulated)
target_link_libraries(ilc_app_simulated PUBLIC ilc_app ilc_sim PRIVATE ilc_warnings)
