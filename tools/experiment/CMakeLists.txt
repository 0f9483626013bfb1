# tools/experiment: the programs of the paper's experiment (the libraries are
# sim/'s ilc_experiment and ilc_sim, and hal/'s CANopen layer).
#   ilc-demo      the experiment, in-process: over the CANopen master and the simulated
#                 cell on a loopback bus (default), or on the simulator directly
#   ilc-scenario  a suite of random valid teachers as sim.demonstration files
if(NOT TARGET ilc_experiment)
  return()
endif()
add_executable(ilc-demo demo_main.cpp)
target_link_libraries(ilc-demo PRIVATE ilc_experiment ilc_warnings)

add_executable(ilc-scenario scenario_main.cpp)
target_link_libraries(ilc-scenario PRIVATE ilc_experiment ilc_warnings)
