# One static library per module (otl_add_module, cmake/OtlModule.cmake); otl::otl is the
# umbrella.  Dependencies run one way:
#   core <- {cluster, features, orf, track} <- label <- pipeline
# A module joins the build (and the umbrella) by existing: lib/<module>/CMakeLists.txt.
add_subdirectory(core)
foreach(module cluster features orf track label pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

get_property(_otl_modules GLOBAL PROPERTY OTL_MODULE_TARGETS)
add_library(otl_all INTERFACE)
set_target_properties(otl_all PROPERTIES EXPORT_NAME otl)
target_link_libraries(otl_all INTERFACE ${_otl_modules})
add_library(otl::otl ALIAS otl_all)

# The C API (otl.h) on top of the modules, outside the umbrella: lib/capi/CMakeLists.txt.
add_subdirectory(capi)
set(OTL_INSTALL_TARGETS ${_otl_modules} otl_all otl_capi PARENT_SCOPE)
