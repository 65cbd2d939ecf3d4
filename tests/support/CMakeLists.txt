# otl::alloc_counter: test-only allocation counting (see include/otl/test/alloc_counter.hpp).
#
# The --wrap options are INTERFACE link options: every binary that links the library gets
# them, since the hooks call __real_malloc & co., which only exist under --wrap.
#
# Sanitizers replace malloc and operator new themselves, so there the library is built
# without hooks (alloc_counting_available() == false) and tests skip.
set(_otl_sanitized_allocator OFF)
if(OTL_SANITIZE OR CMAKE_CXX_FLAGS MATCHES "-fsanitize=[a-z,]*(address|memory|thread)")
  set(_otl_sanitized_allocator ON)
endif()

add_library(otl_alloc_counter STATIC src/alloc_counter.cpp)
add_library(otl::alloc_counter ALIAS otl_alloc_counter)
target_include_directories(otl_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
otl_apply_flags(otl_alloc_counter)

if(_otl_sanitized_allocator)
  target_compile_definitions(otl_alloc_counter PRIVATE OTL_ALLOC_COUNTING=0)
else()
  target_compile_definitions(otl_alloc_counter PRIVATE OTL_ALLOC_COUNTING=1)
  set(_otl_wrapped_allocator_functions malloc calloc realloc free posix_memalign aligned_alloc)
  list(TRANSFORM _otl_wrapped_allocator_functions PREPEND "--wrap=" OUTPUT_VARIABLE _otl_wrap_options)
  list(JOIN _otl_wrap_options "," _otl_wrap_options)
  target_link_options(otl_alloc_counter INTERFACE "LINKER:${_otl_wrap_options}")
endif()
