# KITTI file formats and directory layouts for the host tools and tests (never on the ECU).
# Uses std::string, std::vector and std::filesystem; errors come back as values.
add_library(otl_kitti STATIC
  src/error.cpp
  src/text.cpp
  src/files.cpp
  src/velodyne.cpp
  src/calibration.cpp
  src/labels.cpp
  src/oxts.cpp
  src/detections.cpp
  src/sequence.cpp
  src/dataset.cpp
  src/ground_truth.cpp
  src/label_input.cpp
  src/suspicious.cpp)
add_library(otl::kitti ALIAS otl_kitti)
target_include_directories(otl_kitti
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(otl_kitti PUBLIC otl::core otl::label otl::port_posix)
otl_apply_flags(otl_kitti)
