# sim/: the simulated world of the paper's visual-servoing example (PUMA 560
# arm holding a cube, static pinhole camera, velocity drives, the teacher's
# demonstration) and the simulated cell on a CAN bus. The application that runs
# trials on a cell (simulated or real) is app/.
#
#   ilc_sim_cell (ilc::sim_cell)  header-only, portable (no heap, no exceptions): the
#                                 firmware's plant (polynomial_servo_plant.hpp) for hal/'s
#                                 canopen::SlaveCell. The firmware example uses it.
#   ilc_sim (ilc::sim)            host: the world itself (heap and exceptions), the world
#                                 as a plant, the in-process cell, the direct cell
add_library(ilc_sim_cell INTERFACE)
add_library(ilc::sim_cell ALIAS ilc_sim_cell)
target_include_directories(ilc_sim_cell INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(ilc_sim_cell INTERFACE ilc::hal)
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  return()
endif()

# The synthetic paper-sized plant and its controller set-up (header-only; the
# determinism scenario's source is compiled by each of its programs).
add_library(ilc_synthetic_plant INTERFACE)
target_include_directories(ilc_synthetic_plant INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(ilc_synthetic_plant INTERFACE ilc::core)

add_library(ilc_sim
  src/arm_kinematics.cpp
  src/held_cube.cpp
  src/pinhole_camera.cpp
  src/image_feature_model.cpp
  src/jacobian_bounds.cpp
  src/prng.cpp
  src/joint_drives.cpp
  src/camera_sampler.cpp
  src/demonstration.cpp
  src/trial_reset.cpp
  src/demonstration_check.cpp
  src/teacher_csv.cpp
  src/random_teacher.cpp
  src/world_config.cpp
  src/world.cpp
  src/in_process_cell.cpp
  src/cell_thread.cpp)
add_library(ilc::sim ALIAS ilc_sim)
set_target_properties(ilc_sim PROPERTIES EXPORT_NAME sim)
target_include_directories(ilc_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ilc_sim PUBLIC cxx_std_20)
find_package(Threads REQUIRED)
target_link_libraries(ilc_sim PUBLIC ilc_eigen_config ilc_sim_cell ilc::hal Threads::Threads PRIVATE ilc_warnings)
