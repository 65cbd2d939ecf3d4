#pragma once
// A small JSON value (null, bool, number, string, array, object with insertion-ordered
// keys), a pretty writer and a strict reader.  The writer always produces valid JSON:
// NaN and infinities become null, strings are escaped (control characters as \n or \u00XX,
// invalid UTF-8 bytes as \ufffd), doubles are printed with the fewest digits that read back
// to the same bits, integers exactly.  The reader exists so tests (and the replay's tests)
// can check what was written.

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace otl::report {

class Json {
 public:
  enum class Type { null, boolean, real, integer, unsigned_integer, string, array, object };

  Json() = default;
  Json(std::nullptr_t) {}  // NOLINT(google-explicit-constructor): JSON literals read naturally
  Json(bool b) : type_(Type::boolean), bool_(b) {}  // NOLINT
  Json(double d) : type_(Type::real), real_(d) {}   // NOLINT
  Json(float f) : type_(Type::real), real_(static_cast<double>(f)) {}  // NOLINT
  template <class T, std::enable_if_t<std::is_integral<T>::value && !std::is_same<T, bool>::value &&
                                          std::is_signed<T>::value, int> = 0>
  Json(T v) : type_(Type::integer), int_(static_cast<std::int64_t>(v)) {}  // NOLINT
  template <class T, std::enable_if_t<std::is_integral<T>::value && !std::is_same<T, bool>::value &&
                                          std::is_unsigned<T>::value, int> = 0>
  Json(T v) : type_(Type::unsigned_integer), uint_(static_cast<std::uint64_t>(v)) {}  // NOLINT
  Json(const char* s) : type_(Type::string), string_(s) {}  // NOLINT
  Json(std::string s) : type_(Type::string), string_(std::move(s)) {}  // NOLINT

  static Json array() { return Json(Type::array); }
  static Json object() { return Json(Type::object); }
  /// An array of numbers (e.g. a matrix row).
  template <class T>
  static Json array_of(const std::vector<T>& values) {
    Json a = array();
    for (const T& v : values) a.push(Json(v));
    return a;
  }

  Type type() const noexcept { return type_; }
  bool is_null() const noexcept { return type_ == Type::null; }
  bool is_number() const noexcept {
    return type_ == Type::real || type_ == Type::integer || type_ == Type::unsigned_integer;
  }
  bool is_string() const noexcept { return type_ == Type::string; }
  bool is_array() const noexcept { return type_ == Type::array; }
  bool is_object() const noexcept { return type_ == Type::object; }

  bool as_bool() const noexcept { return bool_; }
  /// Any number as double (0 for non-numbers).
  double as_double() const noexcept;
  std::int64_t as_int() const noexcept { return type_ == Type::unsigned_integer ? static_cast<std::int64_t>(uint_) : int_; }
  std::uint64_t as_uint() const noexcept { return type_ == Type::integer ? static_cast<std::uint64_t>(int_) : uint_; }
  const std::string& as_string() const noexcept { return string_; }

  /// Appends to an array (a null value becomes an empty array first); returns *this.
  Json& push(Json value);
  /// Sets key in an object (a null value becomes an empty object first); an existing key
  /// keeps its position and takes the new value.  Returns *this.
  Json& set(const std::string& key, Json value);

  /// Elements (array) or members (object); 0 otherwise.
  std::size_t size() const noexcept { return type_ == Type::object ? members_.size() : items_.size(); }
  const Json& at(std::size_t i) const { return items_[i]; }
  const std::string& key_at(std::size_t i) const { return members_[i].first; }
  const Json& value_at(std::size_t i) const { return members_[i].second; }
  /// Member of an object, nullptr when absent or not an object.
  const Json* find(const std::string& key) const noexcept;

  /// Same type and value (reals by value, so NaN != NaN); objects compare in order.
  bool operator==(const Json& other) const;
  bool operator!=(const Json& other) const { return !(*this == other); }

 private:
  explicit Json(Type t) : type_(t) {}
  Type type_ = Type::null;
  bool bool_ = false;
  double real_ = 0.0;
  std::int64_t int_ = 0;
  std::uint64_t uint_ = 0;
  std::string string_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

/// Pretty JSON (2-space indent; arrays of scalars on one line), ending in a newline.
std::string to_json(const Json& value);
/// The JSON text of one string, quotes included.
std::string json_quote(const std::string& text);
/// The shortest decimal text of d that reads back to the same double ("null" for NaN/Inf);
/// integral values keep a ".0" so they read back as reals.
std::string json_number(double d);

/// Strict RFC 8259 reader (depth <= 512).  False with error = "offset N: what" on bad input.
bool parse_json(const std::string& text, Json& out, std::string& error);

}  // namespace otl::report
