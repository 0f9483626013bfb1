# tools/train: the controller side over CAN, as programs.
#   ilc-train         the controller process: the experiment over the CANopen master on
#                     SocketCAN (or the cell on a thread over a loopback bus)
#   ilc-log-check     checks a candump log of the cell against the dictionary and the cycle
#   ilc-cycle-report  latency histograms from per-cycle CSVs (tools/hil-bench)
if(NOT TARGET ilc_hal)
  return()
endif()
if(TARGET ilc_app_simulated AND ILC_HAL_HAS_SOCKETCAN AND TARGET ilc_timing)
  add_executable(ilc-train train_main.cpp)
  target_link_libraries(ilc-train PRIVATE ilc_app_simulated ilc::timing ilc_warnings)
endif()
if(ILC_HAL_HOSTED AND TARGET ilc_app)
  add_executable(ilc-log-check log_check_main.cpp)
  target_link_libraries(ilc-log-check PRIVATE ilc_app ilc_warnings)
  add_executable(ilc-cycle-report cycle_report_main.cpp)
  target_link_libraries(ilc-cycle-report PRIVATE ilc_app ilc_warnings)
endif()
