#pragma once
// Shared by the libFuzzer targets: a fuzzer that mutates a CRC-protected file almost never
// hits a valid CRC, so the targets also feed every input with its trailing CRC-32 recomputed
// (a "hostile file with a valid CRC": what the structural checks alone must refuse).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "otl/core/crc32.hpp"
#include "otl/core/span.hpp"

namespace otl::fuzz {

/// The bytes with their last 4 bytes replaced by the little-endian CRC-32 of the others
/// (unchanged when shorter than 5 bytes).
inline std::vector<std::uint8_t> with_crc_resealed(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> out(data, data + size);
  if (size < 5) return out;
  const std::uint32_t crc = otl::crc32(otl::ConstByteSpan(out.data(), size - 4));
  for (std::size_t i = 0; i < 4; ++i) out[size - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  return out;
}

}  // namespace otl::fuzz
