# Fleet merge and model format stability (issue 20): the merge library call, the golden
# model and checkpoint files (tests/data/golden, read on host and under qemu), and the
# `otl model merge` command end to end.
otl_add_test(otl_orf_merge_tests
  SOURCES test_orf_merge.cpp
  LIBS otl::orf otl::alloc_counter)
