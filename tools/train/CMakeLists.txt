# tools/train: the controller side of the cell over CAN.
#   ilc_experiment_app  what ilc-demo, ilc-train and ilc-sim share (options, world config, outputs)
#   ilc_bus_plant       BusPlant (experiment::TrialPlant over a hal::CanBus), the in-process
#                       cell (plant + simulated nodes on a loopback bus, deterministic),
#                       the threaded loopback cell, per-cycle timing
#   ilc-train           the controller process
#   ilc-log-check       checks a candump log of the cell against the dictionary and the cycle
#   ilc-cycle-report    latency/jitter histograms from timing CSVs (tools/hil-bench)
if(NOT TARGET ilc_experiment)
  return()
endif()
add_library(ilc_experiment_app STATIC experiment_options.cpp experiment_session.cpp stop_signal.cpp)
target_include_directories(ilc_experiment_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilc_experiment_app PUBLIC ilc_experiment PRIVATE ilc_warnings)

if(NOT TARGET ilc_hal OR NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/../sim_node/CMakeLists.txt")
  return()
endif()
add_library(ilc_bus_plant STATIC bus_plant.cpp cycle_timing.cpp heartbeat_thread.cpp in_process_cell.cpp threaded_sim.cpp)
target_include_directories(ilc_bus_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(ilc_bus_plant PUBLIC ilc_experiment ilc_sim_node ilc::hal Threads::Threads PRIVATE ilc_warnings)

add_library(ilc_log_check STATIC log_check.cpp)
target_include_directories(ilc_log_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilc_log_check PUBLIC ilc::hal PRIVATE ilc_warnings)
add_executable(ilc-log-check log_check_main.cpp)
target_link_libraries(ilc-log-check PRIVATE ilc_log_check ilc_warnings)

add_library(ilc_latency_stats STATIC latency_stats.cpp)
target_include_directories(ilc_latency_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilc_latency_stats PRIVATE ilc_warnings)
add_executable(ilc-cycle-report cycle_report_main.cpp)
target_link_libraries(ilc-cycle-report PRIVATE ilc_latency_stats ilc_warnings)

if(ILC_HAL_HAS_SOCKETCAN)
  add_executable(ilc-train train_main.cpp)
  target_link_libraries(ilc-train PRIVATE ilc_bus_plant ilc_experiment_app ilc_warnings)
endif()
