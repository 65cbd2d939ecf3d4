# otl::cluster tests (one binary).
otl_add_test(otl_cluster_tests
  SOURCES
    test_cluster_partition.cpp
    test_cluster_geometry.cpp
    test_cluster_caps.cpp
    test_cluster_preprocess.cpp
    test_cluster_kitti.cpp
  LIBS otl::cluster)
