# One static library per module; otl::otl is the umbrella.  Dependencies run one way:
#   core <- {cluster, features, orf, track} <- label <- pipeline
add_subdirectory(core)

add_library(otl_all INTERFACE)
set_target_properties(otl_all PROPERTIES EXPORT_NAME otl)
target_link_libraries(otl_all INTERFACE otl_core)
add_library(otl::otl ALIAS otl_all)
set(OTL_INSTALL_TARGETS otl_core otl_all PARENT_SCOPE)
