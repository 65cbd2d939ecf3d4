# otl::features tests: one binary for the unit, analytic, edge-case, golden and real-data
# tests; the allocation test joins when the counting harness (otl::alloc_counter) exists.
#
# This file doubles as the script of the no-heap symbol check:
#   cmake -DNM=<nm> -DLIBRARY=<archive> -P features_tests.cmake
# fails when the archive references malloc, operator new/delete or the exception runtime.
if(CMAKE_SCRIPT_MODE_FILE)
  execute_process(COMMAND ${NM} -u ${LIBRARY} OUTPUT_VARIABLE undefined RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} failed on ${LIBRARY}")
  endif()
  string(REGEX MATCHALL "[^\n]*(malloc|calloc|realloc|_Znw|_Zna|_Zdl|_Zda|__cxa_throw|__cxa_allocate_exception)[^\n]*"
         hits "${undefined}")
  if(hits)
    message(FATAL_ERROR "heap or exception symbols referenced by ${LIBRARY}:\n${hits}")
  endif()
  message(STATUS "no heap or exception symbols in ${LIBRARY}")
  return()
endif()

set(OTL_FEATURES_TEST_SOURCES
  test_features_layout.cpp test_features_eigen.cpp test_features_hand.cpp
  test_features_shapes.cpp test_features_edges.cpp test_features_golden.cpp
  test_features_real.cpp test_features_reflectance.cpp)
set(OTL_FEATURES_TEST_LIBS otl::features)
if(TARGET otl::cluster)  # the real chain: otl's preprocessing and segmentor, then features
  list(APPEND OTL_FEATURES_TEST_SOURCES test_features_segmentor.cpp)
  list(APPEND OTL_FEATURES_TEST_LIBS otl::cluster)
endif()
if(TARGET otl::alloc_counter)
  list(APPEND OTL_FEATURES_TEST_SOURCES test_features_alloc.cpp)
  list(APPEND OTL_FEATURES_TEST_LIBS otl::alloc_counter)
endif()
otl_add_test(otl_features_tests SOURCES ${OTL_FEATURES_TEST_SOURCES} LIBS ${OTL_FEATURES_TEST_LIBS})
if(COMMAND otl_report_skips)
  otl_report_skips(otl_features_tests)
endif()

# Sanitizer builds reference __asan_stack_malloc_* from every function: not a heap use.
if(CMAKE_NM AND NOT OTL_SANITIZE)
  add_test(NAME otl_features_no_heap_symbols
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBRARY=$<TARGET_FILE:otl_features>
            -P ${CMAKE_CURRENT_LIST_FILE})
endif()
