# The paper's experiment: one runner library used by ilc-demo, ilc-train and the tests.
if(NOT TARGET ilc_sim)
  return()
endif()
add_library(ilc_experiment STATIC experiment_config.cpp experiment_runner.cpp results_writer.cpp)
add_library(ilc::experiment ALIAS ilc_experiment)
target_include_directories(ilc_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ilc_experiment PUBLIC ilc::core ilc::sim PRIVATE ilc_warnings)

add_executable(ilc-demo demo_main.cpp)
target_link_libraries(ilc-demo PRIVATE ilc_experiment ilc_warnings)
