# install(EXPORT) + otlConfig.cmake + version file, so a downstream project can
# find_package(otl) and link otl::otl (tests/consumer checks it on host and aarch64).
include(CMakePackageConfigHelpers)

set(_otl_targets ${OTL_INSTALL_TARGETS} ${OTL_INSTALL_PORT_TARGETS})
install(TARGETS ${_otl_targets} EXPORT otlTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT otlTargets NAMESPACE otl:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/otl)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/otlConfig.cmake.in
  ${PROJECT_BINARY_DIR}/otlConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/otl)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/otlConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/otlConfig.cmake ${PROJECT_BINARY_DIR}/otlConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/otl)
