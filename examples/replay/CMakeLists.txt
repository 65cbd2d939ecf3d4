# otl::replay: what `otl replay` and the real-data pipeline tests share: opening a drive for the
# pipeline and scoring it against ground truth.  Host C++17.
if(NOT TARGET otl::report)
  return()
endif()
add_library(otl_replay STATIC
  src/source.cpp
  src/synthetic_source.cpp
  src/evaluation.cpp
  src/teacher.cpp
  src/resume_state.cpp
  src/options.cpp
  src/replay.cpp
  src/outputs.cpp
  src/frame_exports.cpp
  src/text_stream.cpp
  src/run_directory.cpp)
add_library(otl::replay ALIAS otl_replay)
target_include_directories(otl_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(otl_replay PUBLIC otl::pipeline otl::kitti otl::synth otl::report otl::port_posix otl_build_info)
otl_apply_flags(otl_replay)
