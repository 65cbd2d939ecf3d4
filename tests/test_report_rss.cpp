#include <catch2/catch.hpp>

#include <cstring>
#include <memory>

#include "otl/posix/port.hpp"

TEST_CASE("peak_rss_kb grows with touched memory", "[report][posix]") {
  const long before = otl::posix::peak_rss_kb();
  REQUIRE(before > 0);
  constexpr std::size_t kBytes = 64U << 20U;
  std::unique_ptr<char[]> block(new char[kBytes]);
  std::memset(block.get(), 1, kBytes);  // resident now, so the peak is at least this much
  volatile char sink = block[kBytes / 2];
  (void)sink;
  const long after = otl::posix::peak_rss_kb();
  CHECK(after >= before);
  CHECK(after >= static_cast<long>(kBytes / 1024));
}
