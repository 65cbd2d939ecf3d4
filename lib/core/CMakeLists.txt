otl_add_module(core
  SOURCES
    src/assert.cpp
    src/status.cpp
    src/classes.cpp
    src/crc32.cpp
    src/byte_io.cpp
    src/random.cpp
    src/det_math.cpp
    src/det_trig.cpp
    src/arena.cpp
    src/index_pool.cpp
    src/geometry.cpp
    src/self_test.cpp
  DEPENDS Eigen3::Eigen)
if(OTL_EIGEN_SCALAR)  # 32-bit ARM: see the top-level CMakeLists.txt
  target_compile_definitions(otl_core PUBLIC EIGEN_DONT_VECTORIZE)
endif()

# otl/core/version.hpp from project(otl VERSION ...): generated into the build tree, installed
# beside the other core headers.
set(_otl_generated ${PROJECT_BINARY_DIR}/generated)
configure_file(version.hpp.in ${_otl_generated}/otl/core/version.hpp @ONLY)
target_include_directories(otl_core PUBLIC $<BUILD_INTERFACE:${_otl_generated}>)
install(FILES ${_otl_generated}/otl/core/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/otl/core)
