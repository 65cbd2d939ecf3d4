# Tracker (lib/track) tests.  Included from tests/CMakeLists.txt (paths relative to tests/).
otl_add_test(otl_track_tests
  SOURCES
    test_track_models.cpp test_track_filter.cpp test_track_tracker.cpp test_track_scenarios.cpp
    test_track_faults.cpp test_track_output_rules.cpp test_track_digest.cpp
  LIBS otl::track otl::alloc_counter)
target_include_directories(otl_track_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/track/src)
otl_report_skips(otl_track_tests)

# Real-data test: needs the host KITTI readers (examples/kitti).
if(TARGET otl::kitti)
  otl_add_test(otl_track_kitti_tests SOURCES test_track_kitti.cpp LIBS otl::track otl::kitti)
  otl_report_skips(otl_track_kitti_tests)
endif()

# Real data with a real gap: `otl track` in-process (examples/otl) on the sequence minus 30 frames.
if(TARGET otl_cli)
  otl_add_test(otl_track_gap_kitti_tests SOURCES test_track_gap_kitti.cpp LIBS otl_cli)
  otl_report_skips(otl_track_gap_kitti_tests)
endif()

# The KITTI-style 3D MOT evaluation of `otl track` (examples/otl/mot_eval.cpp), hand-computed cases.
if(TARGET otl_cli)
  otl_add_test(otl_track_eval_tests SOURCES test_track_eval.cpp LIBS otl_cli)
  otl_report_skips(otl_track_eval_tests)
endif()

# otl track beyond the tracker: the AB3DMOT baseline, the PointRCNN parser's bad input, the ego default.
if(TARGET otl_cli)
  otl_add_test(otl_track_cli_tests SOURCES test_track_cli.cpp LIBS otl_cli)
  otl_report_skips(otl_track_cli_tests)
endif()
