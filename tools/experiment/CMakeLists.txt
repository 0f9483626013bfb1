# tools/experiment: the programs of the paper's experiment (the libraries are
# app/'s ilc_app_simulated (the application on sim/'s cells), and hal/'s CANopen layer).
#   ilc-demo      the experiment, in-process: over the CANopen master and the simulated
#                 cell on a loopback bus (default), or on the simulator directly
#   ilc-scenario  a suite of random valid teachers as sim.demonstration files
if(NOT TARGET ilc_app_simulated)
  return()
endif()
add_executable(ilc-demo demo_main.cpp)
target_link_libraries(ilc-demo PRIVATE ilc_app_simulated ilc_warnings)

add_executable(ilc-scenario scenario_main.cpp)
target_link_libraries(ilc-scenario PRIVATE ilc_app_simulated ilc_warnings)
