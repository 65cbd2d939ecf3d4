#include "otl/core/assert.hpp"

namespace otl {
namespace {
AssertHandler g_handler = nullptr;
}  // namespace

AssertHandler set_assert_handler(AssertHandler handler) noexcept {
  AssertHandler previous = g_handler;
  g_handler = handler;
  return previous;
}

namespace detail {
void assert_failed(const char* file, int line, const char* expression) noexcept {
  if (g_handler != nullptr) {
    g_handler(file, line, expression);
    return;
  }
  // No port installed a handler: stop here rather than run on with broken invariants.
  __builtin_trap();
}
}  // namespace detail

}  // namespace otl
