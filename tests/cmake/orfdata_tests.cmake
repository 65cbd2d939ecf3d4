# Ground-truth matching of clusters to KITTI boxes (examples/kitti ground_truth.hpp) and
# `otl dataset` (examples/otl/cmd_dataset.cpp).  The real-data cases run the `otl cluster`
# step through the otl_cli library and skip without the KITTI sample.
if(TARGET otl_cli)
  otl_add_test(otl_kitti_ground_truth_tests SOURCES test_kitti_ground_truth.cpp LIBS otl_cli)
endif()
