/* The allocation-proof harness (tests/support, C++) seen from C: tests/capi/alloc_probe.cpp.
 * Linked on hosts only; the Cortex-M7 image proves the same by linking no allocator. */
#ifndef OTL_CAPI_ALLOC_PROBE_H
#define OTL_CAPI_ALLOC_PROBE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 0 when counting is compiled out (sanitizer builds: ASan owns malloc). */
int otl_test_alloc_counting_available(void);
/* Allocation calls (every operator new form, malloc, calloc, ...) since the process started. */
size_t otl_test_allocations_so_far(void);

#ifdef __cplusplus
}
#endif

#endif /* OTL_CAPI_ALLOC_PROBE_H */
