# Host-only code: KITTI formats, files, the otl command-line tool.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kitti/CMakeLists.txt)
  add_subdirectory(kitti)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/otl/CMakeLists.txt)
  add_subdirectory(otl)
endif()
