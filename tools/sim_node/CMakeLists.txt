# tools/sim_node: ilc-sim, the simulated cell (canopen::SlaveCellLoop around sim::World)
# as a process on a SocketCAN interface.
if(NOT TARGET ilc_app_simulated OR NOT ILC_HAL_HAS_SOCKETCAN OR NOT TARGET ilc_timing)
  return()
endif()
add_executable(ilc-sim sim_main.cpp)
target_link_libraries(ilc-sim PRIVATE ilc_app_simulated ilc::timing ilc_warnings)
