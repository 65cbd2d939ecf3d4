# Ground-truth matching of clusters to KITTI boxes (examples/kitti ground_truth.hpp) and
# `otl dataset` (examples/otl/cmd_dataset.cpp).  The real-data cases run the `otl cluster`
# step through the otl_cli library and skip without the KITTI sample; the ctests run the otl
# target, so cross builds go through qemu.
if(TARGET otl_cli)
  otl_add_test(otl_kitti_ground_truth_tests SOURCES test_kitti_ground_truth.cpp LIBS otl_cli)
  otl_add_test(otl_cli_dataset_tests SOURCES test_cli_dataset.cpp test_cli_libsvm.cpp LIBS otl_cli)

  set(_dataset_out ${CMAKE_CURRENT_BINARY_DIR}/otl-dataset)
  file(MAKE_DIRECTORY ${_dataset_out})
  add_test(NAME otl_cli_dataset_help COMMAND otl dataset --help)
  set_tests_properties(otl_cli_dataset_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: otl dataset")
  add_test(NAME otl_cli_dataset_no_source COMMAND otl dataset --out ${_dataset_out}/x.libsvm)
  set_tests_properties(otl_cli_dataset_no_source PROPERTIES WILL_FAIL TRUE)
  # The write-sample drive (3 frames, one labelled car each): three car rows.
  add_test(NAME otl_cli_dataset_sample
           COMMAND otl dataset ${CMAKE_BINARY_DIR}/examples/otl/otl-sample --out ${_dataset_out}/sample.libsvm)
  set_tests_properties(otl_cli_dataset_sample PROPERTIES FIXTURES_REQUIRED otl_sample
                       PASS_REGULAR_EXPRESSION "RESULT frames=3 rows=3 car=3 pedestrian=0 cyclist=0")
endif()
