# otl::capi: the C API (include/otl/otl.h, C99) over otl::pipeline, built with the lib/ rules
# (no exceptions, RTTI, heap or I/O).  Not part of the otl::otl umbrella: a C integration
# links otl::capi, which brings the modules it needs.  docs/c-api.md.
add_library(otl_capi STATIC src/config.cpp src/pipeline.cpp src/model.cpp)
add_library(otl::capi ALIAS otl_capi)
set_target_properties(otl_capi PROPERTIES EXPORT_NAME capi OUTPUT_NAME otl_capi)
target_include_directories(otl_capi PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(otl_capi PUBLIC otl::pipeline)
otl_apply_flags(otl_capi LIB)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
