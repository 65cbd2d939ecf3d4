# otl::report (issue 8 part 1): metrics, JSON, bird's-eye-view PNG, SVG, HTML, progress.
# Built only where the report library is (it needs Debian's libstb-dev headers).
if(TARGET otl::report)
  otl_add_test(otl_report_tests
    SOURCES test_report_metrics.cpp test_report_json.cpp test_report_bev.cpp test_report_svg.cpp
            test_report_html.cpp test_report_progress.cpp test_report_rss.cpp
            test_report_summary.cpp
    LIBS otl::report)
endif()
