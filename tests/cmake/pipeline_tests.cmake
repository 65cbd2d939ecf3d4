# Pipeline (lib/pipeline) tests.  Included from tests/CMakeLists.txt (paths relative to tests/).
if(TARGET otl::pipeline)
  otl_add_test(otl_pipeline_tests SOURCES test_pipeline_step.cpp LIBS otl::pipeline otl::alloc_counter)
  otl_report_skips(otl_pipeline_tests)
endif()

# Real-data test: the host KITTI readers and the replay's scoring (examples/).
if(TARGET otl::replay)
  otl_add_test(otl_pipeline_kitti_tests SOURCES test_pipeline_kitti.cpp LIBS otl::replay)
  otl_report_skips(otl_pipeline_kitti_tests)
endif()
if(TARGET otl::replay)
  otl_add_test(otl_truth_tests SOURCES test_truth_of_clusters.cpp LIBS otl::replay)
endif()
