#pragma once
// Error values of the KITTI readers.  Every message reads "path:line: what is wrong"
// (or "path: what is wrong" for whole-file problems), so a user can jump to the spot.
// Nothing here throws to the caller: readers catch what the standard library throws.

#include <cstddef>
#include <string>
#include <utility>

namespace otl::kitti {

struct Error {
  std::string message;
};

/// "path:line: what", or "path: what" when line is 0 (whole-file errors).
Error error_at(const std::string& path, std::size_t line, const std::string& what);

/// A value or an Error.  T must be default constructible (holds a default T on failure).
template <class T>
class Expected {
 public:
  Expected(T value) : value_(std::move(value)), ok_(true) {}  // NOLINT: implicit by design
  Expected(Error error) : error_(std::move(error)) {}         // NOLINT

  bool ok() const noexcept { return ok_; }
  explicit operator bool() const noexcept { return ok_; }
  const T& value() const& noexcept { return value_; }
  T& value() & noexcept { return value_; }
  T&& take() noexcept { return std::move(value_); }
  const Error& error() const noexcept { return error_; }

 private:
  T value_{};
  Error error_{};
  bool ok_ = false;
};

}  // namespace otl::kitti
