# The forest's replay buffer (issue 15 item 8).  Included from tests/CMakeLists.txt.
otl_add_test(otl_orf_replay_tests
  SOURCES test_orf_replay.cpp
  LIBS otl::orf otl::alloc_counter)
otl_report_skips(otl_orf_replay_tests)
