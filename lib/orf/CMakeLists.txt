add_library(otl_orf STATIC
  src/forest.cpp
  src/tree.cpp
  src/split_score.cpp
  src/compact_model.cpp
  src/checkpoint.cpp
  src/self_test.cpp)
add_library(otl::orf ALIAS otl_orf)
set_target_properties(otl_orf PROPERTIES EXPORT_NAME orf OUTPUT_NAME otl_orf)
target_include_directories(otl_orf PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(otl_orf PUBLIC otl::core)
otl_apply_flags(otl_orf LIB)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(OTL_MODULE_TARGETS ${OTL_MODULE_TARGETS} otl_orf PARENT_SCOPE)
