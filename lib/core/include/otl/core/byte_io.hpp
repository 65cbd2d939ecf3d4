#pragma once
// Bounds-checked little-endian byte reader and writer over caller-owned spans, for model
// files and checkpoints.  Byte order is explicit (always little-endian), so a file written
// on x86 reads the same on ARM.  Errors are sticky: after the first failure every further
// call returns the same status and changes nothing, so a decoder can read a whole record
// and check status() once; outputs of failed reads are set to zero.

#include <cstddef>
#include <cstdint>

#include "otl/core/span.hpp"
#include "otl/core/status.hpp"

namespace otl {

class ByteWriter {
 public:
  explicit ByteWriter(ByteSpan buffer) noexcept : buffer_(buffer) {}

  Status write_u8(std::uint8_t v) noexcept;
  Status write_u16(std::uint16_t v) noexcept;
  Status write_u32(std::uint32_t v) noexcept;
  Status write_u64(std::uint64_t v) noexcept;
  Status write_i32(std::int32_t v) noexcept;
  Status write_f32(float v) noexcept;
  Status write_f64(double v) noexcept;
  Status write_bytes(ConstByteSpan bytes) noexcept;

  /// Ok, or the first error (Status::out_of_bounds when the buffer was too small).
  Status status() const noexcept { return status_; }
  std::size_t size() const noexcept { return position_; }
  std::size_t remaining() const noexcept { return buffer_.size() - position_; }
  /// The bytes written so far.
  ConstByteSpan written() const noexcept { return ConstByteSpan(buffer_.data(), position_); }

 private:
  Status put(std::uint64_t v, std::size_t bytes) noexcept;
  ByteSpan buffer_;
  std::size_t position_ = 0;
  Status status_ = Status::ok;
};

class ByteReader {
 public:
  explicit ByteReader(ConstByteSpan buffer) noexcept : buffer_(buffer) {}

  Status read_u8(std::uint8_t& v) noexcept;
  Status read_u16(std::uint16_t& v) noexcept;
  Status read_u32(std::uint32_t& v) noexcept;
  Status read_u64(std::uint64_t& v) noexcept;
  Status read_i32(std::int32_t& v) noexcept;
  Status read_f32(float& v) noexcept;
  Status read_f64(double& v) noexcept;
  /// Copies out.size() bytes.
  Status read_bytes(ByteSpan out) noexcept;
  /// Advances over count bytes.
  Status skip(std::size_t count) noexcept;

  /// Ok, or the first error (Status::truncated when the data ended early).
  Status status() const noexcept { return status_; }
  std::size_t position() const noexcept { return position_; }
  std::size_t remaining() const noexcept { return buffer_.size() - position_; }

 private:
  Status take(std::uint64_t& v, std::size_t bytes) noexcept;
  ConstByteSpan buffer_;
  std::size_t position_ = 0;
  Status status_ = Status::ok;
};

}  // namespace otl
