# otl::cluster tests (one binary).  Real-data cases skip without the KITTI sample; the
# allocation case skips under sanitizers (reported as skipped by otl_report_skips).
otl_add_test(otl_cluster_tests
  SOURCES
    test_cluster_partition.cpp
    test_cluster_geometry.cpp
    test_cluster_caps.cpp
    test_cluster_preprocess.cpp
    test_cluster_kitti.cpp
  LIBS otl::cluster otl::alloc_counter)
otl_report_skips(otl_cluster_tests)
