#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

#include "otl/core/byte_io.hpp"

TEST_CASE("ByteWriter writes little-endian regardless of the host", "[core][byte_io]") {
  std::uint8_t buffer[8] = {};
  otl::ByteWriter w(otl::ByteSpan(buffer, sizeof buffer));
  CHECK(w.write_u32(0x04030201U) == otl::Status::ok);
  CHECK(w.write_u16(0x0605U) == otl::Status::ok);
  CHECK(buffer[0] == 1);
  CHECK(buffer[3] == 4);
  CHECK(buffer[4] == 5);
  CHECK(buffer[5] == 6);
  CHECK(w.size() == 6);
}

TEST_CASE("ByteWriter and ByteReader round-trip every type", "[core][byte_io]") {
  std::uint8_t buffer[64] = {};
  otl::ByteWriter w(otl::ByteSpan(buffer, sizeof buffer));
  w.write_u8(0xAB);
  w.write_u16(0xBEEF);
  w.write_u32(0xDEADBEEFU);
  w.write_u64(0x0123456789ABCDEFULL);
  w.write_i32(-123456);
  w.write_f32(-1.5F);
  w.write_f64(std::numeric_limits<double>::denorm_min());
  const std::uint8_t raw[3] = {9, 8, 7};
  w.write_bytes(otl::ConstByteSpan(raw, 3));
  REQUIRE(w.status() == otl::Status::ok);

  otl::ByteReader r(w.written());
  std::uint8_t u8 = 0;
  std::uint16_t u16 = 0;
  std::uint32_t u32 = 0;
  std::uint64_t u64 = 0;
  std::int32_t i32 = 0;
  float f32 = 0;
  double f64 = 0;
  std::uint8_t out[3] = {};
  r.read_u8(u8);
  r.read_u16(u16);
  r.read_u32(u32);
  r.read_u64(u64);
  r.read_i32(i32);
  r.read_f32(f32);
  r.read_f64(f64);
  r.read_bytes(otl::ByteSpan(out, 3));
  REQUIRE(r.status() == otl::Status::ok);
  CHECK(u8 == 0xAB);
  CHECK(u16 == 0xBEEF);
  CHECK(u32 == 0xDEADBEEFU);
  CHECK(u64 == 0x0123456789ABCDEFULL);
  CHECK(i32 == -123456);
  CHECK(f32 == -1.5F);
  CHECK(f64 == std::numeric_limits<double>::denorm_min());
  CHECK(out[2] == 7);
  CHECK(r.remaining() == 0);
}

TEST_CASE("writer overflow is sticky and writes nothing", "[core][byte_io]") {
  std::uint8_t buffer[5] = {0, 0, 0, 0, 0xEE};
  otl::ByteWriter w(otl::ByteSpan(buffer, 4));
  CHECK(w.write_u16(1) == otl::Status::ok);
  CHECK(w.write_u32(2) == otl::Status::out_of_bounds);
  CHECK(w.write_u8(3) == otl::Status::out_of_bounds);  // sticky, although it would fit
  CHECK(w.size() == 2);
  CHECK(buffer[2] == 0);
  CHECK(buffer[4] == 0xEE);
}

TEST_CASE("reader truncation is sticky and zeroes outputs", "[core][byte_io]") {
  const std::uint8_t data[3] = {1, 2, 3};
  otl::ByteReader r(otl::ConstByteSpan(data, 3));
  std::uint16_t a = 0;
  std::uint32_t b = 77;
  std::uint8_t c = 77;
  CHECK(r.read_u16(a) == otl::Status::ok);
  CHECK(a == 0x0201);
  CHECK(r.read_u32(b) == otl::Status::truncated);
  CHECK(b == 0);
  CHECK(r.read_u8(c) == otl::Status::truncated);
  CHECK(c == 0);
  CHECK(r.position() == 2);
  otl::ByteReader empty(otl::ConstByteSpan(nullptr, 0));
  CHECK(empty.skip(1) == otl::Status::truncated);
  std::uint8_t out[2] = {5, 5};
  CHECK(empty.read_bytes(otl::ByteSpan(out, 2)) == otl::Status::truncated);
  CHECK(out[0] == 0);
}
