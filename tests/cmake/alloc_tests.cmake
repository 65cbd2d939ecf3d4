# Allocation-proof harness (tests/support) and its own controls.  Included from
# tests/CMakeLists.txt, so paths are relative to tests/.
add_subdirectory(support)

# otl_report_skips(<test binary>): its test cases that print "SKIPPED: " (see
# OTL_SKIP_WITHOUT_ALLOC_COUNTING) show up in ctest as skipped instead of passed.  Call it
# after otl_add_test(<test binary> ...): catch_discover_tests leaves the discovered names
# in <binary>_TESTS for ctest files included after its own.
function(otl_report_skips target)
  set(skip_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_skips.cmake")
  file(WRITE "${skip_file}"
    "if(${target}_TESTS)\n"
    "  set_tests_properties(\${${target}_TESTS} PROPERTIES SKIP_REGULAR_EXPRESSION \"SKIPPED: \")\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${skip_file}")
endfunction()

otl_add_test(otl_alloc_tests
  SOURCES test_alloc_harness.cpp
  LIBS otl::alloc_counter otl::core)
otl_report_skips(otl_alloc_tests)
