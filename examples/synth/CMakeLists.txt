# otl synth: synthetic KITTI-format drives (host code: std containers, files).
add_library(otl_synth STATIC
  src/det_trig.cpp
  src/config.cpp
  src/world.cpp
  src/traffic.cpp
  src/lidar.cpp
  src/camera.cpp
  src/detector.cpp
  src/generator.cpp
  src/writers.cpp
  src/options.cpp)
add_library(otl::synth ALIAS otl_synth)
set_target_properties(otl_synth PROPERTIES EXPORT_NAME synth OUTPUT_NAME otl_synth)
target_include_directories(otl_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(otl_synth PUBLIC otl::core)
otl_apply_flags(otl_synth)
