# The paper's experiment: one runner library used by ilc-demo, ilc-train and the tests.
if(NOT TARGET ilc_sim)
  return()
endif()
add_library(ilc_experiment STATIC experiment_config.cpp experiment_runner.cpp output_directory.cpp results_writer.cpp)
add_library(ilc::experiment ALIAS ilc_experiment)
target_include_directories(ilc_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilc_experiment PUBLIC ilc::core ilc::sim PRIVATE ilc_warnings)

# ilc-demo shares its options and output writing with ilc-train and ilc-sim
# (tools/train: ilc_experiment_app) and, when hal/ is built, runs over the CAN
# dictionary on an in-process loopback bus (tools/train: ilc_bus_plant). Those
# targets are defined later in tools/; linking them by name is resolved at generate time.
add_executable(ilc-demo demo_main.cpp)
target_link_libraries(ilc-demo PRIVATE ilc_experiment ilc_experiment_app ilc_warnings)
if(TARGET ilc_hal AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/../train/CMakeLists.txt"
   AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/../sim_node/CMakeLists.txt")
  target_link_libraries(ilc-demo PRIVATE ilc_bus_plant)
  target_compile_definitions(ilc-demo PRIVATE ILC_DEMO_HAS_BUS=1)
endif()

# ilc-scenario: a suite of random valid teachers as sim.demonstration files (sim/random_teacher.hpp).
add_executable(ilc-scenario scenario_main.cpp)
target_link_libraries(ilc-scenario PRIVATE ilc_experiment ilc_experiment_app ilc_warnings)
