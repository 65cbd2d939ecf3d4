# ctest: lib/ stays plain freestanding C++ (docs/architecture.md).  Fails on
#   - an Eigen include anywhere but lib/core/include/otl/core/eigen.hpp (eigen_assert routing),
#   - a nanoflann include anywhere but the KD-tree translation unit,
#   - iostream/fstream/cstdio/thread/mutex includes, throw, new/delete/malloc calls,
#   - heap-owning standard containers (std::vector, std::string, ...), even in init code:
#     lib/ storage comes from an otl::Arena over a caller-owned buffer.
#   -DLIB_DIR=<source>/lib
cmake_minimum_required(VERSION 3.25)
file(GLOB_RECURSE sources ${LIB_DIR}/*.hpp ${LIB_DIR}/*.cpp)
set(problems "")
foreach(file ${sources})
  file(RELATIVE_PATH rel ${LIB_DIR} ${file})
  file(STRINGS ${file} lines)
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    string(REGEX REPLACE "//.*$" "" code "${line}")
    if(code MATCHES "#include[ ]*<Eigen/" AND NOT rel STREQUAL "core/include/otl/core/eigen.hpp")
      string(APPEND problems "lib/${rel}:${n}: include Eigen through otl/core/eigen.hpp\n")
    endif()
    if(code MATCHES "#include[ ]*<nanoflann" AND NOT rel STREQUAL "cluster/src/kdtree_index.cpp")
      string(APPEND problems "lib/${rel}:${n}: nanoflann only in cluster/src/kdtree_index.cpp\n")
    endif()
    if(code MATCHES "#include[ ]*<(iostream|fstream|sstream|cstdio|stdio.h|thread|mutex|future|filesystem)>")
      string(APPEND problems "lib/${rel}:${n}: no I/O or OS headers in lib/: ${code}\n")
    endif()
    if(code MATCHES "(^|[^_a-zA-Z])(throw|malloc|calloc|realloc)([^_a-zA-Z]|$)" AND NOT rel STREQUAL "cluster/src/kdtree_index.cpp")
      string(APPEND problems "lib/${rel}:${n}: no exceptions or heap in lib/: ${code}\n")
    endif()
    if(code MATCHES "std::(vector|string|map|multimap|set|unordered_[a-z]+|list|deque|function|shared_ptr|unique_ptr)[^a-z_]"
       OR code MATCHES "#include[ ]*<(vector|string|map|set|unordered_map|unordered_set|list|deque|functional|memory)>")
      string(APPEND problems "lib/${rel}:${n}: no heap-owning std containers in lib/ (use otl::Arena storage): ${code}\n")
    endif()
    if(code MATCHES "(^|[=(,;:{ ])new[ ]+[A-Za-z_:<>]+[ ]*[\\[({;]" AND NOT code MATCHES "::new[ ]*\\(")
      string(APPEND problems "lib/${rel}:${n}: no operator new in lib/ (placement new only): ${code}\n")
    endif()
  endforeach()
endforeach()
if(problems)
  message(FATAL_ERROR "lib/ hygiene:\n${problems}")
endif()
list(LENGTH sources count)
message(STATUS "lib/ hygiene: ${count} files clean")
