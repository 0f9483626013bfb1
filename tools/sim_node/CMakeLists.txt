# tools/sim_node: the simulated cell's CAN nodes (six joint drives, camera, world
# supervisor) as a library, and ilc-sim, the program that runs them on SocketCAN.
if(NOT TARGET ilc_hal OR NOT TARGET ilc_sim)
  return()
endif()
add_library(ilc_sim_node STATIC
  bus_clock.cpp
  logging_bus.cpp
  nmt_slave.cpp
  drive_node.cpp
  camera_node.cpp
  world_node.cpp
  sync_response_timing.cpp
  sim_nodes.cpp)
target_include_directories(ilc_sim_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilc_sim_node PUBLIC ilc::hal ilc::sim PRIVATE ilc_warnings)

if(ILC_HAL_HAS_SOCKETCAN AND TARGET ilc_experiment_app)
  add_executable(ilc-sim sim_main.cpp)
  target_link_libraries(ilc-sim PRIVATE ilc_sim_node ilc_experiment_app ilc_warnings)
endif()
