// Counting hooks behind otl/test/alloc_counter.hpp.
//
// Every hook counts, trips an active NoAllocScope, then calls the real C allocator
// through __real_* (the names -Wl,--wrap gives the unwrapped functions).  operator new
// calls __real_malloc directly, never malloc: that would be wrapped too and every new
// would be counted twice.

#include "otl/test/alloc_counter.hpp"

#ifndef OTL_ALLOC_COUNTING
#error "OTL_ALLOC_COUNTING must be defined by tests/support/CMakeLists.txt"
#endif

#if OTL_ALLOC_COUNTING

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <new>

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t count, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void __real_free(void* p);
int __real_posix_memalign(void** out, std::size_t alignment, std::size_t size);
void* __real_aligned_alloc(std::size_t alignment, std::size_t size);
}

namespace {

// Plain atomics with constant initialisation: the hooks run before main() and during
// static destruction, so they must not depend on any constructor having run.
std::atomic<std::size_t> g_allocations{0};
std::atomic<std::size_t> g_deallocations{0};
std::atomic<int> g_no_alloc_depth{0};

void write_stderr(const char* text) noexcept {
  std::size_t length = 0;
  while (text[length] != '\0') ++length;
  // Best effort: we are about to abort, a short write changes nothing.
  const ssize_t ignored = ::write(2, text, length);
  (void)ignored;
}

// Formats value in decimal without allocating (no snprintf: it may malloc).
void write_stderr_decimal(std::size_t value) noexcept {
  char digits[24];
  char* cursor = digits + sizeof digits;
  *--cursor = '\0';
  do {
    *--cursor = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value != 0);
  write_stderr(cursor);
}

void count_allocation(const char* entry_point, std::size_t bytes) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (g_no_alloc_depth.load(std::memory_order_relaxed) > 0) {
    write_stderr("heap allocation inside NoAllocScope via ");
    write_stderr(entry_point);
    write_stderr(" (");
    write_stderr_decimal(bytes);
    write_stderr(" bytes)\n");
    // Lift the guard first: a SIGABRT handler (Catch2 installs one) allocates to report.
    g_no_alloc_depth.store(0, std::memory_order_relaxed);
    std::abort();
  }
}

void count_deallocation(const void* p) noexcept {
  if (p != nullptr) g_deallocations.fetch_add(1, std::memory_order_relaxed);
}

// posix_memalign wants a power of two that is a multiple of sizeof(void*).
std::size_t malloc_alignment(std::align_val_t alignment) noexcept {
  const auto requested = static_cast<std::size_t>(alignment);
  return requested < sizeof(void*) ? sizeof(void*) : requested;
}

void* try_allocate(std::size_t bytes, std::align_val_t alignment) noexcept {
  if (bytes == 0) bytes = 1;  // new must return a unique pointer for size 0
  if (static_cast<std::size_t>(alignment) <= __STDCPP_DEFAULT_NEW_ALIGNMENT__) return __real_malloc(bytes);
  void* p = nullptr;
  return __real_posix_memalign(&p, malloc_alignment(alignment), bytes) == 0 ? p : nullptr;
}

// The standard's new loop: retry through the new_handler, throw bad_alloc without one.
void* allocate_or_throw(const char* entry_point, std::size_t bytes, std::align_val_t alignment) {
  count_allocation(entry_point, bytes);
  for (;;) {
    if (void* p = try_allocate(bytes, alignment)) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

void* allocate_or_null(const char* entry_point, std::size_t bytes, std::align_val_t alignment) noexcept {
  try {
    return allocate_or_throw(entry_point, bytes, alignment);
  } catch (...) {
    return nullptr;
  }
}

constexpr std::align_val_t kDefaultAlignment{__STDCPP_DEFAULT_NEW_ALIGNMENT__};

void release(void* p) noexcept {
  count_deallocation(p);
  __real_free(p);
}

}  // namespace

// --- the 8 operator new forms --------------------------------------------------------
void* operator new(std::size_t bytes) { return allocate_or_throw("operator new", bytes, kDefaultAlignment); }
void* operator new[](std::size_t bytes) { return allocate_or_throw("operator new[]", bytes, kDefaultAlignment); }
void* operator new(std::size_t bytes, const std::nothrow_t&) noexcept {
  return allocate_or_null("operator new(nothrow)", bytes, kDefaultAlignment);
}
void* operator new[](std::size_t bytes, const std::nothrow_t&) noexcept {
  return allocate_or_null("operator new[](nothrow)", bytes, kDefaultAlignment);
}
void* operator new(std::size_t bytes, std::align_val_t alignment) {
  return allocate_or_throw("operator new(align_val_t)", bytes, alignment);
}
void* operator new[](std::size_t bytes, std::align_val_t alignment) {
  return allocate_or_throw("operator new[](align_val_t)", bytes, alignment);
}
void* operator new(std::size_t bytes, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return allocate_or_null("operator new(align_val_t, nothrow)", bytes, alignment);
}
void* operator new[](std::size_t bytes, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return allocate_or_null("operator new[](align_val_t, nothrow)", bytes, alignment);
}

// --- the 12 operator delete forms: aligned blocks come from posix_memalign, which free()
// releases, so every form ends in the same release() ------------------------------------
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete(void* p, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }

// --- the C allocator, seen through -Wl,--wrap=<name> ------------------------------------
extern "C" {
void* __wrap_malloc(std::size_t size) {
  count_allocation("malloc", size);
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t count, std::size_t size) {
  count_allocation("calloc", count * size);
  return __real_calloc(count, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  count_allocation("realloc", size);
  return __real_realloc(p, size);
}
void __wrap_free(void* p) { release(p); }
int __wrap_posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count_allocation("posix_memalign", size);
  return __real_posix_memalign(out, alignment, size);
}
void* __wrap_aligned_alloc(std::size_t alignment, std::size_t size) {
  count_allocation("aligned_alloc", size);
  return __real_aligned_alloc(alignment, size);
}
}  // extern "C"

namespace otl::test {
bool alloc_counting_available() noexcept { return true; }
std::size_t allocations_so_far() noexcept { return g_allocations.load(std::memory_order_relaxed); }
std::size_t deallocations_so_far() noexcept { return g_deallocations.load(std::memory_order_relaxed); }
NoAllocScope::NoAllocScope() noexcept { g_no_alloc_depth.fetch_add(1, std::memory_order_relaxed); }
NoAllocScope::~NoAllocScope() { g_no_alloc_depth.fetch_sub(1, std::memory_order_relaxed); }
}  // namespace otl::test

#else  // !OTL_ALLOC_COUNTING: sanitizer builds, where ASan owns the allocator

namespace otl::test {
bool alloc_counting_available() noexcept { return false; }
std::size_t allocations_so_far() noexcept { return 0; }
std::size_t deallocations_so_far() noexcept { return 0; }
NoAllocScope::NoAllocScope() noexcept = default;
NoAllocScope::~NoAllocScope() = default;
}  // namespace otl::test

#endif
