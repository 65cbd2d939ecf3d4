# The C API example (C99): the ECU loop over the built-in drive.  ecu_scene is a library of
# its own because the C API tests (tests/capi) step the same frames.
add_library(otl_ecu_scene STATIC ecu_scene.c)
add_library(otl::ecu_scene ALIAS otl_ecu_scene)
target_include_directories(otl_ecu_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(otl_ecu_scene PUBLIC otl::capi)
otl_apply_flags(otl_ecu_scene)

add_executable(otl_c_ecu_loop main.c)
target_link_libraries(otl_c_ecu_loop PRIVATE otl::ecu_scene otl::capi)
otl_apply_flags(otl_c_ecu_loop)
