# Online Random Forest tests (issue 5).  The split-rule tests drive one tree through the
# module's internal headers, hence the extra include directory.
otl_add_test(otl_orf_tests
  SOURCES test_orf_split.cpp test_orf_learning.cpp test_orf_model.cpp
  LIBS otl::orf otl::alloc_counter)
target_include_directories(otl_orf_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/orf/src)
otl_report_skips(otl_orf_tests)
