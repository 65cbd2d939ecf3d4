/* A tiny assertion harness for the C API tests (C99, no framework): a failed check prints
 * file:line and what was expected, and is counted; the runner's exit status is the verdict. */
#ifndef OTL_CAPI_CHECK_H
#define OTL_CAPI_CHECK_H

#include <stdio.h>

#include "otl/otl.h"

extern int g_capi_checks;
extern int g_capi_failures;

#define CHECK(cond)                                                        \
  do {                                                                     \
    ++g_capi_checks;                                                       \
    if (!(cond)) {                                                         \
      ++g_capi_failures;                                                   \
      printf("%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);      \
    }                                                                      \
  } while (0)

/* expr must return the status expected (both printed by name when not). */
#define CHECK_STATUS(expr, expected)                                                         \
  do {                                                                                       \
    const int capi_got_ = (int)(expr);                                                       \
    ++g_capi_checks;                                                                         \
    if (capi_got_ != (int)(expected)) {                                                      \
      ++g_capi_failures;                                                                     \
      printf("%s:%d: %s returned %s, expected %s\n", __FILE__, __LINE__, #expr,              \
             otl_status_string(capi_got_), otl_status_string((int)(expected)));              \
    }                                                                                        \
  } while (0)

#endif /* OTL_CAPI_CHECK_H */
