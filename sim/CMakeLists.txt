# sim/: the simulated world of the paper's visual-servoing example (PUMA 560
# arm holding a cube, static pinhole camera, velocity drives, the teacher's
# demonstration). Host-side code: it uses the heap and exceptions.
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
  src/world.cpp)
add_library(ilc::sim ALIAS ilc_sim)
set_target_properties(ilc_sim PROPERTIES EXPORT_NAME sim)
target_include_directories(ilc_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ilc_sim PUBLIC cxx_std_20)
target_link_libraries(ilc_sim PUBLIC ilc_eigen_config PRIVATE ilc_warnings)
