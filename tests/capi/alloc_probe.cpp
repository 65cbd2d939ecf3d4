// alloc_probe.h: the counters of otl::test (tests/support/alloc_counter.hpp) for C callers.
#include "alloc_probe.h"

#include "otl/test/alloc_counter.hpp"

extern "C" int otl_test_alloc_counting_available(void) { return otl::test::alloc_counting_available() ? 1 : 0; }
extern "C" size_t otl_test_allocations_so_far(void) { return otl::test::allocations_so_far(); }
