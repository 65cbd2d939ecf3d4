# otl::cluster tests (one binary).  Real-data cases skip without the KITTI sample; the
# allocation case skips under sanitizers (reported as skipped by otl_report_skips).
otl_add_test(otl_cluster_tests
  SOURCES
    test_cluster_partition.cpp
    test_cluster_geometry.cpp
    test_cluster_caps.cpp
    test_cluster_preprocess.cpp
    test_cluster_kitti.cpp
    test_cluster_degenerate.cpp
  LIBS otl::cluster otl::kitti otl::alloc_counter)
otl_report_skips(otl_cluster_tests)

# `otl cluster` (examples/otl/cmd_cluster.cpp): usage errors and a run on the synthetic
# sample that `otl write-sample` creates (a ground plane and one car: at least one cluster).
if(TARGET otl)
  add_test(NAME otl_cli_cluster_help COMMAND otl cluster --help)
  add_test(NAME otl_cli_cluster_bad_flag COMMAND otl cluster --bogus x.bin)
  add_test(NAME otl_cli_cluster_bad_tolerance COMMAND otl cluster --tolerance 0 x.bin)
  add_test(NAME otl_cli_cluster_missing_file COMMAND otl cluster /nonexistent/000000.bin)
  set_tests_properties(otl_cli_cluster_bad_flag otl_cli_cluster_bad_tolerance otl_cli_cluster_missing_file
                       PROPERTIES WILL_FAIL TRUE)
  add_test(NAME otl_cli_cluster_sample
           COMMAND otl cluster ${CMAKE_BINARY_DIR}/examples/otl/otl-sample/velodyne/0000/000000.bin
                   --z-min -10 --repeat 2)
  set_tests_properties(otl_cli_cluster_sample PROPERTIES FIXTURES_REQUIRED otl_sample
                       PASS_REGULAR_EXPRESSION "RESULT clusters=[1-9][0-9]* points_in=[1-9]")
endif()
