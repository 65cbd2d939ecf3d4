#include "otl/core/byte_io.hpp"

#include <cstring>

namespace otl {

Status ByteWriter::put(std::uint64_t v, std::size_t bytes) noexcept {
  if (status_ != Status::ok) return status_;
  if (bytes > remaining()) {
    status_ = Status::out_of_bounds;
    return status_;
  }
  for (std::size_t i = 0; i < bytes; ++i) {
    buffer_[position_ + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  position_ += bytes;
  return Status::ok;
}

Status ByteWriter::write_u8(std::uint8_t v) noexcept { return put(v, 1); }
Status ByteWriter::write_u16(std::uint16_t v) noexcept { return put(v, 2); }
Status ByteWriter::write_u32(std::uint32_t v) noexcept { return put(v, 4); }
Status ByteWriter::write_u64(std::uint64_t v) noexcept { return put(v, 8); }
Status ByteWriter::write_i32(std::int32_t v) noexcept { return put(static_cast<std::uint32_t>(v), 4); }

Status ByteWriter::write_f32(float v) noexcept {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  return put(bits, 4);
}

Status ByteWriter::write_f64(double v) noexcept {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  return put(bits, 8);
}

Status ByteWriter::write_bytes(ConstByteSpan bytes) noexcept {
  if (status_ != Status::ok) return status_;
  if (bytes.size() > remaining()) {
    status_ = Status::out_of_bounds;
    return status_;
  }
  if (!bytes.empty()) std::memcpy(buffer_.data() + position_, bytes.data(), bytes.size());
  position_ += bytes.size();
  return Status::ok;
}

Status ByteReader::take(std::uint64_t& v, std::size_t bytes) noexcept {
  v = 0;
  if (status_ != Status::ok) return status_;
  if (bytes > remaining()) {
    status_ = Status::truncated;
    return status_;
  }
  for (std::size_t i = 0; i < bytes; ++i) {
    v |= static_cast<std::uint64_t>(buffer_[position_ + i]) << (8 * i);
  }
  position_ += bytes;
  return Status::ok;
}

Status ByteReader::read_u8(std::uint8_t& v) noexcept {
  std::uint64_t raw = 0;
  const Status s = take(raw, 1);
  v = static_cast<std::uint8_t>(raw);
  return s;
}

Status ByteReader::read_u16(std::uint16_t& v) noexcept {
  std::uint64_t raw = 0;
  const Status s = take(raw, 2);
  v = static_cast<std::uint16_t>(raw);
  return s;
}

Status ByteReader::read_u32(std::uint32_t& v) noexcept {
  std::uint64_t raw = 0;
  const Status s = take(raw, 4);
  v = static_cast<std::uint32_t>(raw);
  return s;
}

Status ByteReader::read_u64(std::uint64_t& v) noexcept { return take(v, 8); }

Status ByteReader::read_i32(std::int32_t& v) noexcept {
  std::uint32_t raw = 0;
  const Status s = read_u32(raw);
  std::memcpy(&v, &raw, sizeof v);
  return s;
}

Status ByteReader::read_f32(float& v) noexcept {
  std::uint32_t raw = 0;
  const Status s = read_u32(raw);
  std::memcpy(&v, &raw, sizeof v);
  return s;
}

Status ByteReader::read_f64(double& v) noexcept {
  std::uint64_t raw = 0;
  const Status s = take(raw, 8);
  std::memcpy(&v, &raw, sizeof v);
  return s;
}

Status ByteReader::read_bytes(ByteSpan out) noexcept {
  if (status_ == Status::ok && out.size() > remaining()) status_ = Status::truncated;
  if (status_ != Status::ok) {
    if (!out.empty()) std::memset(out.data(), 0, out.size());
    return status_;
  }
  if (!out.empty()) std::memcpy(out.data(), buffer_.data() + position_, out.size());
  position_ += out.size();
  return Status::ok;
}

Status ByteReader::skip(std::size_t count) noexcept {
  if (status_ != Status::ok) return status_;
  if (count > remaining()) {
    status_ = Status::truncated;
    return status_;
  }
  position_ += count;
  return Status::ok;
}

}  // namespace otl
