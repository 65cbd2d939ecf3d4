# C API tests (lib/capi, tests/capi).  Included from tests/CMakeLists.txt (paths relative to tests/).
#   otl_capi_tests          the C tests (C99, own harness), with the heap probe and the ECU preset
#   otl_capi_oracle_tests   C API == direct C++ Pipeline on the C example's frames (Catch2)
#   otl_c_ecu_loop          the C example runs, learns and saves its model
# The Cortex-M7 image of the same C tests: ports/baremetal (otl_m7_capi_tests).
if(TARGET otl::capi AND TARGET otl::ecu_scene)
  add_executable(otl_capi_tests capi/test_capi.c)
  target_link_libraries(otl_capi_tests PRIVATE otl::capi otl::ecu_scene)
  target_include_directories(otl_capi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/capi)
  target_compile_definitions(otl_capi_tests PRIVATE OTL_CAPI_LARGE_BUFFERS)
  if(TARGET otl::alloc_counter)
    target_sources(otl_capi_tests PRIVATE capi/alloc_probe.cpp)
    target_link_libraries(otl_capi_tests PRIVATE otl::alloc_counter)
    target_compile_definitions(otl_capi_tests PRIVATE OTL_CAPI_ALLOC_PROBE)
  endif()
  otl_apply_flags(otl_capi_tests)
  add_test(NAME otl_capi_tests COMMAND otl_capi_tests)
  set_tests_properties(otl_capi_tests PROPERTIES FAIL_REGULAR_EXPRESSION "RESULT: FAIL" TIMEOUT 600)

  otl_add_test(otl_capi_oracle_tests SOURCES capi/test_capi_vs_cpp.cpp LIBS otl::capi otl::ecu_scene otl::pipeline)
  target_compile_definitions(otl_capi_oracle_tests PRIVATE OTL_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/data/golden")

  add_test(NAME otl_c_ecu_loop COMMAND otl_c_ecu_loop ${CMAKE_CURRENT_BINARY_DIR}/c_ecu_loop_model.bin)
  set_tests_properties(otl_c_ecu_loop PROPERTIES PASS_REGULAR_EXPRESSION "compact model [0-9]+ bytes" TIMEOUT 600)
endif()
