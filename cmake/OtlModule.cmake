# otl_add_module(<name> SOURCES <src>... DEPENDS <target>... [OUTSIDE_UMBRELLA])
#
# One lib/ module: static library otl_<name> (alias otl::<name>, exported as otl::<name>),
# public headers in lib/<name>/include/ (otl/<name>/... ; capi's otl/otl.h), built with the
# LIB flags (no exceptions, no RTTI), headers installed.  DEPENDS are PUBLIC links: only
# modules of a lower layer (docs/architecture.md; ctest otl_architecture checks it).
# Unless OUTSIDE_UMBRELLA, the target is recorded in the global property OTL_MODULE_TARGETS,
# from which lib/CMakeLists.txt builds the otl::otl umbrella and the install set; capi stays
# outside (a C integration links otl::capi alone) and lib/CMakeLists.txt installs it by name.
# Keep SOURCES one file a line: several people add files to modules at once.
function(otl_add_module name)
  cmake_parse_arguments(ARG "OUTSIDE_UMBRELLA" "" "SOURCES;DEPENDS" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS OR NOT ARG_SOURCES)
    message(FATAL_ERROR "otl_add_module(${name}): SOURCES <files> DEPENDS <targets> [OUTSIDE_UMBRELLA] "
                        "expected, got: ${ARGN}")
  endif()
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
  if(NOT ARG_OUTSIDE_UMBRELLA)
    set_property(GLOBAL APPEND PROPERTY OTL_MODULE_TARGETS ${target})
  endif()
endfunction()
