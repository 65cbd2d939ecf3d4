add_library(otl_track STATIC
  src/motion_model.cpp
  src/ukf.cpp
  src/imm_pda.cpp
  src/tracker_config.cpp
  src/tracker.cpp
  src/self_test.cpp)
add_library(otl::track ALIAS otl_track)
set_target_properties(otl_track PROPERTIES EXPORT_NAME track OUTPUT_NAME otl_track)
target_include_directories(otl_track PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(otl_track PUBLIC otl::core)
otl_apply_flags(otl_track LIB)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(OTL_MODULE_TARGETS ${OTL_MODULE_TARGETS} otl_track PARENT_SCOPE)
