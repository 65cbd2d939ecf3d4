find_package(Catch2 2 REQUIRED)
include(Catch)

# Where the real KITTI sample lives; tests that need it SKIP when it is absent.
# $OTL_DATA_DIR overrides this at run time.
set(OTL_DEFAULT_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/kitti" CACHE PATH
    "Default directory of the real KITTI sample used by tests")

option(OTL_TEST_PCH "Precompile catch.hpp for the test binaries" ON)

add_library(otl_catch_main OBJECT catch_main.cpp)
target_link_libraries(otl_catch_main PUBLIC Catch2::Catch2 otl::port_posix)

# otl_add_test(<name> SOURCES ... LIBS ...): one Catch2 binary, every TEST_CASE a ctest.
function(otl_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE otl_catch_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE OTL_DEFAULT_DATA_DIR="${OTL_DEFAULT_DATA_DIR}")
  otl_apply_flags(${name})
  # catch.hpp is ~17k lines: precompiled once per binary it saves ~5 s a test file.
  # (catch_main.cpp is a separate object library: it defines CATCH_CONFIG_RUNNER first.)
  if(OTL_TEST_PCH)
    target_precompile_headers(${name} PRIVATE <catch2/catch.hpp>)
  endif()
  # [slow] marks host-logic tests that take minutes under qemu and check nothing
  # platform-dependent that a faster test does not (e.g. long generated drives): cross
  # builds leave them out.
  # [heavy] marks real-data sweeps of the host tools (minutes of full replays) that run no
  # code a lighter test does not: the asan preset leaves them out (the 10-frame real-data
  # replay otl_replay_real_data_short runs there instead).
  set(spec)
  if(CMAKE_CROSSCOMPILING)
    set(spec TEST_SPEC "~[slow]~[.]")  # an exclusion-only spec would also select hidden tests
  elseif(OTL_SANITIZE)
    set(spec TEST_SPEC "~[heavy]~[.]")
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}: " DISCOVERY_TIMEOUT 120 ${spec})
endfunction()

otl_add_test(otl_core_tests
  SOURCES
    test_status.cpp test_assert.cpp test_static_vector.cpp test_ring_buffer.cpp
    test_index_pool.cpp test_arena.cpp test_random.cpp test_det_math.cpp
    test_crc32.cpp test_byte_io.cpp test_geometry.cpp
  LIBS otl::core)

otl_add_test(otl_port_posix_tests SOURCES test_posix_file.cpp LIBS otl::port_posix)

# Test groups owned by their own files (one owner per file).
# Each tests/cmake/<group>_tests.cmake registers that group's binaries.
file(GLOB OTL_TEST_GROUPS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/*_tests.cmake)
foreach(group ${OTL_TEST_GROUPS})
  include(${group})
endforeach()

# Downstream use: install + find_package(otl) + link otl::otl + run.
if(NOT OTL_SANITIZE)
  add_test(NAME otl_consumer
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DTOOLCHAIN=${CMAKE_TOOLCHAIN_FILE} "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
            -DCXX=${CMAKE_CXX_COMPILER} -DCC=${CMAKE_C_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
  set_tests_properties(otl_consumer PROPERTIES TIMEOUT 300)
endif()

if(OTL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Every TEST_CASE name survives ctest discovery (no ';'), with a negative control.
add_test(NAME otl_test_names
  COMMAND ${CMAKE_COMMAND} -DTEST_DIR=${CMAKE_CURRENT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/test_names.cmake)
add_test(NAME otl_test_names_detects_semicolons
  COMMAND ${CMAKE_COMMAND} -DTEST_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data/test_name_violations
          -P ${CMAKE_CURRENT_SOURCE_DIR}/test_names.cmake)
set_tests_properties(otl_test_names_detects_semicolons PROPERTIES WILL_FAIL TRUE)

# lib/ stays freestanding-clean: no Eigen/nanoflann includes outside their one place, no
# I/O headers, no throw, no heap (source scan; the bare-metal nm check proves the binary).
add_test(NAME otl_lib_hygiene
  COMMAND ${CMAKE_COMMAND} -DLIB_DIR=${PROJECT_SOURCE_DIR}/lib -P ${CMAKE_CURRENT_SOURCE_DIR}/lib_hygiene.cmake)
add_test(NAME otl_lib_hygiene_detects_violations
  COMMAND ${CMAKE_COMMAND} -DLIB_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data/hygiene_violations
          -P ${CMAKE_CURRENT_SOURCE_DIR}/lib_hygiene.cmake)
set_tests_properties(otl_lib_hygiene_detects_violations PROPERTIES
  PASS_REGULAR_EXPRESSION "iostream.*operator new.*exceptions or heap.*through otl/core/eigen.hpp.*std containers")
