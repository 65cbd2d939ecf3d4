# otl::features: the 61-dimensional cluster descriptor (paper Table II, algorithms.md §8).
add_library(otl_features STATIC
  src/symmetric_eigen3.cpp
  src/cluster_moments.cpp
  src/slices.cpp
  src/intensity.cpp
  src/extractor.cpp
  src/self_test.cpp)
add_library(otl::features ALIAS otl_features)
set_target_properties(otl_features PROPERTIES EXPORT_NAME features OUTPUT_NAME otl_features)
target_include_directories(otl_features PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(otl_features PUBLIC otl::core)
otl_apply_flags(otl_features LIB)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(OTL_MODULE_TARGETS ${OTL_MODULE_TARGETS} otl_features PARENT_SCOPE)
