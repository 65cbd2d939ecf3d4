# Host-only code: KITTI formats, files, synthetic drives, the otl command-line tool.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kitti/CMakeLists.txt)
  add_subdirectory(kitti)
endif()
# A fuzz-only build (the fuzz preset) needs the readers: KITTI I/O, and report + replay (with
# the synthetic drives its in-memory source uses) for the resume state; not the otl tool.
set(_otl_fuzz_only OFF)
if(OTL_FUZZ AND NOT OTL_BUILD_TESTS)
  set(_otl_fuzz_only ON)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/synth/CMakeLists.txt)
  add_subdirectory(synth)
endif()
# The C API's ECU loop (C99; also built by the cross presets, its tests run under qemu).
add_subdirectory(c_ecu_loop)
# report, replay and the otl tool: host tools (OTL_BUILD_HOST_TOOLS, off in cross presets).
if(NOT OTL_BUILD_HOST_TOOLS)
  return()
endif()
# otl/host/build_commit.hpp: the git commit of the build, for `otl --version` and metrics.json
# (regenerated on every build, rewritten only when it changes).
set(OTL_BUILD_COMMIT_HEADER ${PROJECT_BINARY_DIR}/generated-host/otl/host/build_commit.hpp)
add_custom_target(otl_build_commit
  COMMAND ${CMAKE_COMMAND} -D SOURCE_DIR=${PROJECT_SOURCE_DIR} -D OUT=${OTL_BUILD_COMMIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_build_commit.cmake
  BYPRODUCTS ${OTL_BUILD_COMMIT_HEADER}
  COMMENT "otl build commit")
add_library(otl_build_info INTERFACE)
target_include_directories(otl_build_info INTERFACE ${PROJECT_BINARY_DIR}/generated-host)
add_dependencies(otl_build_info otl_build_commit)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/report/CMakeLists.txt)
  add_subdirectory(report)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/replay/CMakeLists.txt)
  add_subdirectory(replay)
endif()
if(_otl_fuzz_only)
  return()
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/otl/CMakeLists.txt)
  add_subdirectory(otl)
endif()
