# otl_add_module(<name> SOURCES <src>... DEPENDS <target>...)
#
# One lib/ module: static library otl_<name> (alias otl::<name>, exported as otl::<name>),
# public headers in lib/<name>/include/otl/<name>/, built with the LIB flags (no exceptions,
# no RTTI), installed, and recorded in the global property OTL_MODULE_TARGETS, from which
# lib/CMakeLists.txt builds the otl::otl umbrella and the install set.
function(otl_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  set(target otl_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(otl::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_DEPENDS})
  otl_apply_flags(${target} LIB)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set_property(GLOBAL APPEND PROPERTY OTL_MODULE_TARGETS ${target})
endfunction()
