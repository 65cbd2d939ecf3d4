#pragma once
// Unaligned little-endian loads and stores for the in-place compact model (the byte
// reader/writer is sequential; the model is read and written at computed offsets).

#include <cstdint>
#include <cstring>

namespace otl::orf::detail {

inline std::uint16_t load_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t load_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline float load_f32(const std::uint8_t* p) noexcept {
  const std::uint32_t bits = load_u32(p);
  float v = 0.0F;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}
inline void store_u16(std::uint8_t* p, std::uint32_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v & 0xFFU);
  p[1] = static_cast<std::uint8_t>((v >> 8) & 0xFFU);
}
inline void store_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  store_u16(p, v & 0xFFFFU);
  store_u16(p + 2, v >> 16);
}
inline void store_f32(std::uint8_t* p, float v) noexcept {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  store_u32(p, bits);
}

}  // namespace otl::orf::detail
