#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include "otl/core/crc32.hpp"

namespace {
otl::ConstByteSpan bytes_of(const char* text) {
  return otl::ConstByteSpan(reinterpret_cast<const std::uint8_t*>(text), std::strlen(text));
}
// Bitwise CRC-32, the oracle for the table-driven one.
std::uint32_t crc32_bitwise(const std::vector<std::uint8_t>& data) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::uint8_t b : data) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320U & (0U - (c & 1U)));
  }
  return ~c;
}
}  // namespace

TEST_CASE("CRC-32 check values", "[core][crc]") {
  CHECK(otl::crc32(bytes_of("123456789")) == 0xCBF43926U);
  CHECK(otl::crc32(bytes_of("")) == 0U);
  CHECK(otl::crc32(bytes_of("The quick brown fox jumps over the lazy dog")) == 0x414FA339U);
}

TEST_CASE("CRC-32 incremental equals one-shot and the bitwise oracle", "[core][crc]") {
  std::vector<std::uint8_t> data(1000);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>((i * 131U + 7U) & 0xFFU);
  otl::Crc32 crc;
  crc.update(data.data(), 333);
  crc.update(data.data() + 333, data.size() - 333);
  CHECK(crc.value() == otl::crc32(otl::ConstByteSpan(data.data(), data.size())));
  CHECK(crc.value() == crc32_bitwise(data));
  crc.reset();
  CHECK(crc.value() == 0U);
}
