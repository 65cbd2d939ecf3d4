# ctest: every Catch2 TEST_CASE name can become a ctest.  catch_discover_tests() splits names
# at ';' (a CMake list separator), and the pieces match no test, so Catch2 runs nothing and the
# entry "passes": a test named "a; b" would never run.  -DTEST_DIR=<source>/tests
cmake_minimum_required(VERSION 3.25)
file(GLOB sources ${TEST_DIR}/*.cpp)
set(problems "")
foreach(file ${sources})
  file(RELATIVE_PATH rel ${TEST_DIR} ${file})
  file(STRINGS ${file} lines REGEX "TEST_CASE\\(\"")
  foreach(line IN LISTS lines)
    if(line MATCHES "TEST_CASE\\(\"[^\"]*;")
      string(APPEND problems "tests/${rel}: a TEST_CASE name contains ';' (ctest would never run it): ${line}\n")
    endif()
  endforeach()
endforeach()
if(problems)
  message(FATAL_ERROR "${problems}")
endif()
message(STATUS "test names: ok")
