# Host-only code: KITTI formats, files, synthetic drives, the otl command-line tool.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kitti/CMakeLists.txt)
  add_subdirectory(kitti)
endif()
# A fuzz-only build (the fuzz preset) needs the readers and nothing else.
if(OTL_FUZZ AND NOT OTL_BUILD_TESTS)
  return()
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/synth/CMakeLists.txt)
  add_subdirectory(synth)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/otl/CMakeLists.txt)
  add_subdirectory(otl)
endif()
