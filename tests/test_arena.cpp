#include <catch2/catch.hpp>

#include <cstdint>

#include "otl/core/arena.hpp"

TEST_CASE("Arena aligns, bounds and reports", "[core][arena]") {
  alignas(16) unsigned char buffer[40];
  otl::Arena arena(buffer, sizeof buffer);
  auto* c = arena.allocate<char>(1);
  REQUIRE(c != nullptr);
  auto* d = arena.allocate<double>(2);
  REQUIRE(d != nullptr);
  CHECK(reinterpret_cast<std::uintptr_t>(d) % alignof(double) == 0);
  CHECK(arena.used() == 8 + 16);
  CHECK(arena.allocate<double>(3) == nullptr);
  CHECK(arena.failed_bytes() == 24);
  CHECK(arena.allocate<double>(2) != nullptr);
  CHECK(arena.remaining() == 0);
  CHECK(arena.allocate<std::uint64_t>(SIZE_MAX / 4) == nullptr);  // overflowing request
  CHECK(arena.allocate_bytes(1, 3) == nullptr);                  // not a power of two
  arena.reset();
  CHECK(arena.used() == 0);
  CHECK(arena.allocate_bytes(1, 2 * otl::Arena::kBufferAlignment) == nullptr);  // beyond the buffer contract
  CHECK(otl::Arena::bytes_for<double>(2) == 16 + 7);
  otl::Arena empty;
  CHECK(empty.allocate<int>(1) == nullptr);
}
