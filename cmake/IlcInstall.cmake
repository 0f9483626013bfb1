# Install rules: find_package(ilc) + target_link_libraries(app ilc::core).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ILC_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/ilc")
set(_ilc_export_targets ilc_eigen_config ilc_core)
if(TARGET ilc_hal)
  list(APPEND _ilc_export_targets ilc_hal)
endif()
install(TARGETS ${_ilc_export_targets} EXPORT ilcTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY core/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET ilc_hal)
  install(DIRECTORY hal/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
install(EXPORT ilcTargets NAMESPACE ilc:: DESTINATION ${ILC_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/ilcConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/ilcConfig.cmake"
  INSTALL_DESTINATION ${ILC_INSTALL_CMAKEDIR})
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/ilcConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/ilcConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/ilcConfigVersion.cmake"
  DESTINATION ${ILC_INSTALL_CMAKEDIR})
