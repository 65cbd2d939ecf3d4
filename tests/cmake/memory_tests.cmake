# required_bytes() = init() run against a counting arena, for every module (issue 18 item 3).
# Included from tests/CMakeLists.txt, so paths are relative to tests/.
otl_add_test(otl_memory_tests
  SOURCES test_required_bytes.cpp
  LIBS otl::pipeline)
