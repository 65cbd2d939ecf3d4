add_library(otl_core STATIC
  src/assert.cpp
  src/status.cpp
  src/crc32.cpp
  src/byte_io.cpp
  src/random.cpp
  src/det_math.cpp
  src/arena.cpp
  src/index_pool.cpp
  src/geometry.cpp
  src/self_test.cpp)
add_library(otl::core ALIAS otl_core)
set_target_properties(otl_core PROPERTIES EXPORT_NAME core OUTPUT_NAME otl_core)
target_include_directories(otl_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(otl_core PUBLIC Eigen3::Eigen)
otl_apply_flags(otl_core LIB)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
