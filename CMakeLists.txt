cmake_minimum_required(VERSION 3.25)
project(otl VERSION 0.3.0 LANGUAGES C CXX
        DESCRIPTION "Online transfer learning of a LiDAR object classifier for automotive ECUs")

# Tests, examples and -Werror only when otl is the top-level project (a consumer that
# add_subdirectory()s us gets the libraries and nothing else).
set(OTL_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(OTL_TOP_LEVEL ON)
endif()

set(OTL_BAREMETAL OFF)
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(OTL_BAREMETAL ON)
endif()

set(_otl_host_default ON)
if(OTL_BAREMETAL)
  set(_otl_host_default OFF)
endif()
option(OTL_BUILD_TESTS    "Build the Catch2 tests"                         ${OTL_TOP_LEVEL})
option(OTL_BUILD_EXAMPLES "Build the host examples (KITTI I/O, otl tool)"  ${OTL_TOP_LEVEL})
# The host tools on top of the library (report, replay, the otl command line) are host-only
# code: the cross presets leave them out to keep emulated CI short (their tests run on the
# host and under ASan); KITTI I/O and the synthetic drives stay, the ARM tests use them.
option(OTL_BUILD_HOST_TOOLS "Build otl::report, otl::replay and the otl tool" ON)
# The benchmark programs (tests/bench; ctest runs each with --smoke).  Off in the sanitizer
# and emulated presets, where timings mean nothing and CI time is scarce.
option(OTL_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(OTL_WERROR         "Treat warnings as errors"                        OFF)
option(OTL_SANITIZE       "Build with AddressSanitizer + UBSan"             OFF)
option(OTL_FUZZ           "Build the libFuzzer targets (clang only)"        OFF)
set(OTL_CHECK_LEVEL "2" CACHE STRING
    "OTL_ASSERT policy: 0 = no checks, 1 = cheap checks, 2 = all checks (tests)")
set_property(CACHE OTL_CHECK_LEVEL PROPERTY STRINGS 0 1 2)

if(OTL_BAREMETAL)
  set(OTL_BUILD_TESTS OFF)
  set(OTL_BUILD_EXAMPLES OFF)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# C: the C API's header, example and tests (lib/capi, examples/c_ecu_loop, tests/capi).
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every executable of a build lands in build/<preset>/bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_program(OTL_CCACHE ccache)
if(OTL_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${OTL_CCACHE})
endif()
if(OTL_CCACHE AND NOT CMAKE_C_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${OTL_CCACHE})
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(OtlFlags)
include(OtlModule)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# x86 = ARM: Eigen's NEON code for 32-bit ARM divides and takes square roots through
# reciprocal estimates (ARMv7 NEON has no IEEE divide) and NEON flushes float denormals, so
# vectorised results differ from x86-64's and aarch64's (the cluster digests did).  On 32-bit
# ARM, Eigen runs its scalar code (IEEE, the same bits as the other targets).  lib/core makes
# the definition PUBLIC, so every otl target and every consumer of the installed package
# compiles Eigen the same way (vectorised and scalar Eigen in one program would break the
# one-definition rule).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm($|v[4-7])")
  set(OTL_EIGEN_SCALAR ON)
else()
  set(OTL_EIGEN_SCALAR OFF)
endif()

# Before any add_subdirectory(): a directory added while testing is still off gets no
# CTestTestfile, so its add_test()s (ports/baremetal) would silently vanish.
if(OTL_BUILD_TESTS OR OTL_FUZZ OR OTL_BAREMETAL)
  enable_testing()
endif()

add_subdirectory(lib)
add_subdirectory(ports)

if(OTL_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(OTL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(OTL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(OtlInstall)
