# KITTI I/O tests (examples/kitti).  Real-data cases read $OTL_DATA_DIR or OTL_DEFAULT_DATA_DIR
# and skip with a warning when neither exists; malformed-file cases write to a temp dir.
if(TARGET otl::kitti)
  otl_add_test(otl_kitti_tests
    SOURCES
      test_kitti_velodyne.cpp test_kitti_calibration.cpp test_kitti_labels.cpp
      test_kitti_detections.cpp test_kitti_oxts.cpp test_kitti_sequence.cpp test_kitti_suspicious.cpp
    LIBS otl::kitti)
endif()
