# otl replay's exports and report pages (issue 19 items 4, 5): the KITTI object / tracking
# results and PCD files read back by independent readers, the report's links and interrupted
# notice, otl view, and index.html in headless Chromium at 600 px (SKIPPED without chromium).
# They replay the synthetic drive of tests/cmake/replay_tests.cmake (its fixture).
if(TARGET otl_cli AND TARGET otl::replay)
  otl_add_test(otl_report_export_tests
    SOURCES test_report_exports.cpp test_report_browser.cpp
    LIBS otl_cli)
  target_compile_definitions(otl_report_export_tests PRIVATE
    OTL_REPLAY_DRIVE_DIR="${CMAKE_CURRENT_BINARY_DIR}/otl-replay-drive")
  set(_export_tests_include "${CMAKE_CURRENT_BINARY_DIR}/otl_report_export_tests_properties.cmake")
  file(WRITE "${_export_tests_include}"
    "if(otl_report_export_tests_TESTS)\n"
    "  set_tests_properties(\${otl_report_export_tests_TESTS} PROPERTIES FIXTURES_REQUIRED otl_replay_drive\n"
    "                       SKIP_REGULAR_EXPRESSION \"SKIPPED: \")\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_export_tests_include}")
endif()
