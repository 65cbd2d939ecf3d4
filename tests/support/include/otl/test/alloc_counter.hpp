#pragma once
// Allocation-proof harness for tests (library otl::alloc_counter, never linked into lib/).
//
// Linking otl::alloc_counter replaces every C++17 global operator new/delete form and, by
// -Wl,--wrap, malloc, calloc, realloc, free, posix_memalign and aligned_alloc of every
// object file in the test binary.  The wrap matters: Eigen allocates through std::malloc,
// not operator new.  Not seen: allocations made inside shared libraries by their own
// code (glibc's strdup, getline, ...); libstdc++.so's C++ allocations do reach our
// operator new.
//
// Counting is process-wide (every thread), so a region can only over-count, never miss.
//
//   otl::test::AllocRegion region;
//   ... steady-state code ...
//   const std::size_t n = region.allocations();   // read BEFORE any Catch2 macro:
//   CHECK(n == 0);                                 // Catch allocates (messages, sections)
//
//   { otl::test::NoAllocScope guard; hot_path(); }  // any allocation: message + abort()
//
// Under AddressSanitizer (OTL_SANITIZE) ASan owns malloc and operator new, so nothing is
// replaced: the library still links, alloc_counting_available() is false, every count
// reads 0, and tests must skip: start them with OTL_SKIP_WITHOUT_ALLOC_COUNTING().

#include <cstddef>

namespace otl::test {

/// False when the hooks are compiled out (sanitizer builds); counts are then meaningless.
bool alloc_counting_available() noexcept;

/// Allocation calls (every new form, malloc, calloc, realloc, posix_memalign,
/// aligned_alloc) since the start of the process.
std::size_t allocations_so_far() noexcept;
/// Deallocation calls (every delete form, free) since the start of the process.
std::size_t deallocations_so_far() noexcept;

/// Counts the allocations and deallocations made between its construction and the read.
class AllocRegion {
 public:
  AllocRegion() noexcept
      : allocations_at_start_(allocations_so_far()), deallocations_at_start_(deallocations_so_far()) {}
  AllocRegion(const AllocRegion&) = delete;
  AllocRegion& operator=(const AllocRegion&) = delete;

  std::size_t allocations() const noexcept { return allocations_so_far() - allocations_at_start_; }
  std::size_t deallocations() const noexcept { return deallocations_so_far() - deallocations_at_start_; }

 private:
  std::size_t allocations_at_start_;
  std::size_t deallocations_at_start_;
};

/// While one is alive, any allocation writes "heap allocation inside NoAllocScope via
/// <entry point> (<n> bytes)" to stderr with write(2) and calls abort(), so a debugger
/// (gdb, or qemu -g for cross builds) stops at the allocating call.  Deallocations are
/// allowed: releasing memory obtained before the scope is not a steady-state cost.
/// Scopes nest; the guard is process-wide.
class NoAllocScope {
 public:
  NoAllocScope() noexcept;
  ~NoAllocScope();
  NoAllocScope(const NoAllocScope&) = delete;
  NoAllocScope& operator=(const NoAllocScope&) = delete;
};

/// Makes p observable, so the optimizer cannot drop a new/delete or malloc/free pair
/// (it may elide both when the memory is never used).
inline void keep_alive(const void* p) noexcept { __asm__ __volatile__("" : : "g"(p) : "memory"); }

}  // namespace otl::test

/// First statement of a Catch2 test case that needs counting.  Catch2 v2 has no SKIP, so
/// it prints why (a WARN starting "SKIPPED: ") and returns; otl_report_skips(<binary>)
/// in tests/cmake/alloc_tests.cmake makes ctest report such tests as skipped.  Expands
/// to Catch2 macros: include <catch2/catch.hpp> before using it.
#define OTL_SKIP_WITHOUT_ALLOC_COUNTING()                                                   \
  do {                                                                                      \
    if (!::otl::test::alloc_counting_available()) {                                         \
      WARN("SKIPPED: allocation counting is compiled out in sanitizer builds (ASan owns "   \
           "malloc and operator new); the non-sanitizer builds carry the heap proof");      \
      return;                                                                               \
    }                                                                                       \
  } while (false)
