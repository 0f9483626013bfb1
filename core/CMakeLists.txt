# core/: header-only, no heap, no exceptions, no RTTI, no I/O, no clock.
add_library(ilc_core INTERFACE)
add_library(ilc::core ALIAS ilc_core)
set_target_properties(ilc_core PROPERTIES EXPORT_NAME core)
target_include_directories(ilc_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ilc_core INTERFACE ilc_eigen_config)
