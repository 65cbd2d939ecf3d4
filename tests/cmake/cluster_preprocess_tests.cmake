# The Preprocessor's fast paths against straightforward references, bit for bit: the voxel
# table (growth, dense tiles, floor edges), the block-bounded RANSAC scoring, and the whole
# paper chain against a point-by-point reference on random scenes and the real KITTI frames
# (those skip without the data).
otl_add_test(otl_cluster_preprocess_tests
  SOURCES test_cluster_preprocess_exact.cpp
  LIBS otl::cluster otl::kitti)
