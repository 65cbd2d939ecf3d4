#pragma once
// Status codes shared by every otl module.  lib/ reports every failure through these
// values (no exceptions); each value is documented because host tools print them and
// ECU integrations log them.

#include <cstdint>

namespace otl {

enum class Status : std::uint8_t {
  ok = 0,                ///< The operation did everything it was asked to.
  capacity_exceeded,     ///< A fixed capacity was reached: what fitted was kept, the rest was dropped and counted.
  invalid_argument,      ///< An argument is outside its documented domain (null view, negative size, bad index).
  invalid_config,        ///< A config failed validate(): a field is out of range or fields contradict each other.
  not_initialized,       ///< The object was used before a successful init().
  non_finite_input,      ///< An input value is NaN or infinite.
  out_of_bounds,         ///< A read or write would cross the end of a buffer (byte reader/writer, spans).
  truncated,             ///< Serialized data ended before the structure it describes was complete.
  bad_magic,             ///< Serialized data does not start with the expected magic number.
  unsupported_version,   ///< Serialized data has a format version this build cannot read.
  checksum_mismatch,     ///< The CRC32 stored with serialized data does not match its content.
  corrupt_data,          ///< Serialized data is well framed but its content is inconsistent (hostile or damaged).
  time_not_increasing,   ///< A timestamp is not strictly greater than the previous one.
  numerical_failure,     ///< A numeric step failed (matrix not positive definite, division by ~0); state was reset or kept.
  empty_input,           ///< The input holds nothing to work on (empty frame, empty cluster).
  not_found,             ///< A looked-up item does not exist.
};

/// Short, stable, lower-case name of a status ("capacity_exceeded"); never null.
const char* to_string(Status status) noexcept;

/// True when status is Status::ok.
constexpr bool is_ok(Status status) noexcept { return status == Status::ok; }

}  // namespace otl
