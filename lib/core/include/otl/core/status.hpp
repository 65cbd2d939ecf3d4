#pragma once
// Status codes shared by every otl module.  lib/ reports every failure through these
// values (no exceptions); each value is documented because host tools print them and
// ECU integrations log them.

#include <cstddef>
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

/// The last enumerator: kept beside the enum so the table below is checked against it.
constexpr Status kLastStatus = Status::not_found;

/// One row per Status, in enum order: its stable name and its severity.  When one call or
/// frame meets several conditions it reports the most severe (higher wins); every module
/// takes the order from here.  Data problems rank above capacity limits, structural errors
/// (bad config, damaged files, use before init) above everything a good frame can meet.
struct StatusInfo {
  Status status;
  const char* name;
  std::uint8_t severity;
};
inline constexpr StatusInfo kStatusTable[] = {
    {Status::ok, "ok", 0},
    {Status::capacity_exceeded, "capacity_exceeded", 2},
    {Status::invalid_argument, "invalid_argument", 3},
    {Status::invalid_config, "invalid_config", 7},
    {Status::not_initialized, "not_initialized", 7},
    {Status::non_finite_input, "non_finite_input", 5},
    {Status::out_of_bounds, "out_of_bounds", 4},
    {Status::truncated, "truncated", 7},
    {Status::bad_magic, "bad_magic", 7},
    {Status::unsupported_version, "unsupported_version", 7},
    {Status::checksum_mismatch, "checksum_mismatch", 7},
    {Status::corrupt_data, "corrupt_data", 7},
    {Status::time_not_increasing, "time_not_increasing", 7},
    {Status::numerical_failure, "numerical_failure", 6},
    {Status::empty_input, "empty_input", 1},
    {Status::not_found, "not_found", 7},
};
constexpr std::size_t kStatusCount = sizeof(kStatusTable) / sizeof(kStatusTable[0]);

namespace detail {
constexpr bool status_table_in_enum_order() noexcept {
  for (std::size_t i = 0; i < kStatusCount; ++i) {
    if (static_cast<std::size_t>(kStatusTable[i].status) != i) return false;
  }
  return static_cast<std::size_t>(kLastStatus) + 1 == kStatusCount;
}
}  // namespace detail
static_assert(detail::status_table_in_enum_order(), "kStatusTable: one row per Status, in enum order");

/// Short, stable, lower-case name of a status ("capacity_exceeded"); never null.
const char* to_string(Status status) noexcept;

/// The status's rank in kStatusTable (values outside the enum rank highest).
constexpr int severity(Status status) noexcept {
  const auto i = static_cast<std::size_t>(status);
  return i < kStatusCount ? kStatusTable[i].severity : 255;
}

/// The more severe of a and b (a when they rank the same).
constexpr Status more_severe(Status a, Status b) noexcept { return severity(b) > severity(a) ? b : a; }

/// True when status is Status::ok.
constexpr bool is_ok(Status status) noexcept { return status == Status::ok; }

}  // namespace otl
