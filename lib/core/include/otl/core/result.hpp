#pragma once
// Result<T>: a value or a Status, for functions that produce something or fail.
// No exceptions: value() on a failed result trips OTL_ASSERT and returns a
// default-constructed fallback, so release builds stay defined.

#include <new>
#include <type_traits>
#include <utility>

#include "otl/core/assert.hpp"
#include "otl/core/status.hpp"

namespace otl {

template <class T>
class Result {
  static_assert(std::is_default_constructible<T>::value,
                "Result<T> keeps a default T as the fallback of a failed value() call");

 public:
  /// A successful result holding value.
  Result(const T& value) : status_(Status::ok), value_(value) {}  // NOLINT: implicit by design
  Result(T&& value) : status_(Status::ok), value_(std::move(value)) {}  // NOLINT
  /// A failed result; status must not be Status::ok.
  Result(Status status) : status_(status), value_() {  // NOLINT
    OTL_ASSERT(status != Status::ok);
    if (status_ == Status::ok) status_ = Status::invalid_argument;
  }

  bool ok() const noexcept { return status_ == Status::ok; }
  explicit operator bool() const noexcept { return ok(); }
  Status status() const noexcept { return status_; }

  const T& value() const& noexcept {
    OTL_ASSERT(ok());
    return value_;
  }
  T& value() & noexcept {
    OTL_ASSERT(ok());
    return value_;
  }
  T value_or(const T& fallback) const { return ok() ? value_ : fallback; }

 private:
  Status status_;
  T value_;
};

}  // namespace otl
