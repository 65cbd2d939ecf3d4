# Fleet merge and model format stability (issue 20): the merge library call, and the golden
# model and checkpoint files of tests/data/golden, read from the source tree on the host and
# under qemu (user-mode emulation sees the host's files), so on every target.
otl_add_test(otl_orf_fleet_tests
  SOURCES test_orf_merge.cpp test_orf_golden.cpp
  LIBS otl::orf otl::alloc_counter)
target_compile_definitions(otl_orf_fleet_tests PRIVATE OTL_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/data/golden")
