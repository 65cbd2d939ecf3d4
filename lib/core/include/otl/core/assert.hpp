#pragma once
// The one assert macro of otl.
//
// Policy, chosen at build time with OTL_CHECK_LEVEL (CMake cache variable, global):
//   0  no checks: OTL_ASSERT and OTL_ASSERT_EXPENSIVE compile to nothing
//   1  cheap checks: OTL_ASSERT calls the hook, OTL_ASSERT_EXPENSIVE compiles to nothing
//   2  all checks (tests): both call the hook
// A failed check calls the handler installed with set_assert_handler() (a port decides
// what happens: the POSIX port prints file:line and aborts, a test may count and go on).
// With no handler installed a failed check traps.  Code after an OTL_ASSERT must still
// be safe when the handler returns: checks never replace status handling.

namespace otl {

/// Called with the file, line and text of a failed check.  May return.
using AssertHandler = void (*)(const char* file, int line, const char* expression);

/// Installs handler (nullptr restores the default, which traps); returns the previous one.
AssertHandler set_assert_handler(AssertHandler handler) noexcept;

namespace detail {
/// Routes a failed check to the installed handler.
void assert_failed(const char* file, int line, const char* expression) noexcept;
}  // namespace detail

}  // namespace otl

#ifndef OTL_CHECK_LEVEL
#define OTL_CHECK_LEVEL 1
#endif

#define OTL_DETAIL_CHECK(cond)                                             \
  do {                                                                     \
    if (!(cond)) ::otl::detail::assert_failed(__FILE__, __LINE__, #cond); \
  } while (false)
#define OTL_DETAIL_NO_CHECK(cond) \
  do {                            \
    (void)sizeof(!(cond));        \
  } while (false)

#if OTL_CHECK_LEVEL >= 1
#define OTL_ASSERT(cond) OTL_DETAIL_CHECK(cond)
#else
#define OTL_ASSERT(cond) OTL_DETAIL_NO_CHECK(cond)
#endif

#if OTL_CHECK_LEVEL >= 2
#define OTL_ASSERT_EXPENSIVE(cond) OTL_DETAIL_CHECK(cond)
#else
#define OTL_ASSERT_EXPENSIVE(cond) OTL_DETAIL_NO_CHECK(cond)
#endif
