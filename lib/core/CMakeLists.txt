otl_add_module(core
  SOURCES
    src/assert.cpp
    src/status.cpp
    src/crc32.cpp
    src/byte_io.cpp
    src/random.cpp
    src/det_math.cpp
    src/arena.cpp
    src/index_pool.cpp
    src/geometry.cpp
    src/self_test.cpp
  DEPENDS Eigen3::Eigen)
