# Label Generator (lib/label) tests.  Included from tests/CMakeLists.txt (paths relative to tests/).
otl_add_test(otl_label_tests
  SOURCES
    test_label_camera.cpp test_label_annotator.cpp test_label_discriminator.cpp test_label_selector.cpp
  LIBS otl::label otl::alloc_counter)
otl_report_skips(otl_label_tests)

# The real KITTI calibration (host readers, examples/kitti); SKIPs without the data.
if(TARGET otl::kitti)
  otl_add_test(otl_label_kitti_tests SOURCES test_label_kitti.cpp LIBS otl::label otl::kitti)
  otl_report_skips(otl_label_kitti_tests)
endif()
