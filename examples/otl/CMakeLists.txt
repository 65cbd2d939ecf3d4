# The otl command-line tool (host only).  Commands are registered in commands.cpp.
# The commands are a library so tests can run them in-process (tests/cmake/featcli_tests.cmake).
add_library(otl_cli STATIC commands.cpp cmd_info.cpp cmd_write_sample.cpp cmd_orf.cpp libsvm.cpp cmd_track.cpp mot_eval.cpp
  ab3dmot_baseline.cpp
  cluster_frame.cpp cmd_cluster.cpp cmd_features.cpp cmd_synth.cpp cmd_replay.cpp
  cmd_dataset.cpp cmd_view.cpp args.cpp)
target_include_directories(otl_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(otl_cli PUBLIC otl::kitti otl::orf otl::track otl::cluster otl::features otl::synth otl::report otl::replay)
otl_apply_flags(otl_cli)
add_executable(otl main.cpp)
target_link_libraries(otl PRIVATE otl_cli)
otl_apply_flags(otl)

if(OTL_BUILD_TESTS)
  # Same default as tests/CMakeLists.txt (which is configured after this directory).
  set(_otl_data_dir "${PROJECT_SOURCE_DIR}/../shared/data/kitti")
  if(DEFINED OTL_DEFAULT_DATA_DIR)
    set(_otl_data_dir "${OTL_DEFAULT_DATA_DIR}")
  endif()

  add_test(NAME otl_cli_help COMMAND otl --help)
  add_test(NAME otl_cli_info_help COMMAND otl info --help)
  add_test(NAME otl_cli_unknown_command COMMAND otl bogus)
  add_test(NAME otl_cli_unknown_flag COMMAND otl info --bogus .)
  add_test(NAME otl_cli_info_missing_dir COMMAND otl info /nonexistent)
  set_tests_properties(otl_cli_unknown_command otl_cli_unknown_flag otl_cli_info_missing_dir
                       PROPERTIES WILL_FAIL TRUE)

  # write-sample then info on it: the demo fallback when the KITTI data is absent.
  set(_otl_sample_dir "${CMAKE_CURRENT_BINARY_DIR}/otl-sample")
  add_test(NAME otl_cli_write_sample COMMAND otl write-sample ${_otl_sample_dir})
  add_test(NAME otl_cli_info_sample COMMAND otl info ${_otl_sample_dir})
  set_tests_properties(otl_cli_write_sample PROPERTIES FIXTURES_SETUP otl_sample)
  set_tests_properties(otl_cli_info_sample PROPERTIES FIXTURES_REQUIRED otl_sample
                       PASS_REGULAR_EXPRESSION "boxes without points: +0")

  # otl info on the real data; skipped (not failed) when neither $OTL_DATA_DIR nor the
  # default data directory exists.
  add_test(NAME otl_cli_info_real_data
           COMMAND ${CMAKE_COMMAND} -DOTL=$<TARGET_FILE:otl> "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
                   -DDATA_DIR=${_otl_data_dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_info_on_data.cmake)
  set_tests_properties(otl_cli_info_real_data PROPERTIES SKIP_REGULAR_EXPRESSION "real KITTI data absent: skipped")
endif()
