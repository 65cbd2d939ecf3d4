# Host and embedded-Linux glue: monotonic clock, stderr log, the assert hook, file helpers
# (whole-file read, atomic write).  C++17 with exceptions allowed; never linked into lib/.
add_library(otl_port_posix STATIC
  src/port.cpp
  src/file.cpp)
add_library(otl::port_posix ALIAS otl_port_posix)
set_target_properties(otl_port_posix PROPERTIES EXPORT_NAME port_posix OUTPUT_NAME otl_port_posix)
target_include_directories(otl_port_posix PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(otl_port_posix PUBLIC otl_core)
otl_apply_flags(otl_port_posix)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(OTL_INSTALL_PORT_TARGETS otl_port_posix PARENT_SCOPE)
