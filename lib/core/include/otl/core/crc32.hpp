#pragma once
// CRC-32 (IEEE 802.3 / zlib / PNG: reflected polynomial 0xEDB88320, initial value and
// final xor 0xFFFFFFFF).  Check value: crc32("123456789") == 0xCBF43926.

#include <cstddef>
#include <cstdint>

#include "otl/core/span.hpp"

namespace otl {

class Crc32 {
 public:
  /// Feeds bytes into the running checksum.
  void update(ConstByteSpan bytes) noexcept;
  void update(const void* data, std::size_t size) noexcept;
  /// The checksum of everything fed so far.
  std::uint32_t value() const noexcept { return ~register_; }
  void reset() noexcept { register_ = 0xFFFFFFFFU; }

 private:
  std::uint32_t register_ = 0xFFFFFFFFU;
};

/// One-shot CRC-32 of bytes.
std::uint32_t crc32(ConstByteSpan bytes) noexcept;

}  // namespace otl
