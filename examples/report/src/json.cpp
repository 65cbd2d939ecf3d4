#include "otl/report/json.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace otl::report {

double Json::as_double() const noexcept {
  switch (type_) {
    case Type::real: return real_;
    case Type::integer: return static_cast<double>(int_);
    case Type::unsigned_integer: return static_cast<double>(uint_);
    default: return 0.0;
  }
}

Json& Json::push(Json value) {
  if (type_ == Type::null) type_ = Type::array;
  items_.push_back(std::move(value));
  return *this;
}

Json& Json::set(const std::string& key, Json value) {
  if (type_ == Type::null) type_ = Type::object;
  for (auto& member : members_) {
    if (member.first == key) {
      member.second = std::move(value);
      return *this;
    }
  }
  members_.emplace_back(key, std::move(value));
  return *this;
}

const Json* Json::find(const std::string& key) const noexcept {
  if (type_ != Type::object) return nullptr;
  for (const auto& member : members_) {
    if (member.first == key) return &member.second;
  }
  return nullptr;
}

bool Json::operator==(const Json& other) const {
  if (type_ != other.type_) return false;
  switch (type_) {
    case Type::null: return true;
    case Type::boolean: return bool_ == other.bool_;
    case Type::real: return real_ == other.real_;
    case Type::integer: return int_ == other.int_;
    case Type::unsigned_integer: return uint_ == other.uint_;
    case Type::string: return string_ == other.string_;
    case Type::array: return items_ == other.items_;
    case Type::object: return members_ == other.members_;
  }
  return false;
}

// ---- writing ------------------------------------------------------------------------------

namespace {

/// Length of the valid UTF-8 sequence at s[i] (1..4), or 0 when it is not valid.
std::size_t utf8_sequence_length(const std::string& s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char lead = byte(i);
  std::size_t length = 0;
  std::uint32_t code = 0;
  if (lead < 0x80U) return 1;
  if ((lead & 0xE0U) == 0xC0U) {
    length = 2;
    code = lead & 0x1FU;
  } else if ((lead & 0xF0U) == 0xE0U) {
    length = 3;
    code = lead & 0x0FU;
  } else if ((lead & 0xF8U) == 0xF0U) {
    length = 4;
    code = lead & 0x07U;
  } else {
    return 0;
  }
  if (i + length > s.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0U) != 0x80U) return 0;
    code = (code << 6U) | (byte(i + k) & 0x3FU);
  }
  const std::uint32_t smallest[] = {0, 0, 0x80U, 0x800U, 0x10000U};
  const bool overlong = code < smallest[length];
  const bool surrogate = code >= 0xD800U && code <= 0xDFFFU;
  return overlong || surrogate || code > 0x10FFFFU ? 0 : length;
}

void append_escaped_byte(std::string& out, char c) {
  switch (c) {
    case '"': out += "\\\""; return;
    case '\\': out += "\\\\"; return;
    case '\n': out += "\\n"; return;
    case '\r': out += "\\r"; return;
    case '\t': out += "\\t"; return;
    case '\b': out += "\\b"; return;
    case '\f': out += "\\f"; return;
    default: break;
  }
  if (static_cast<unsigned char>(c) < 0x20U) {
    char buffer[8];
    std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
    out += buffer;
  } else {
    out += c;
  }
}

bool is_scalar(const Json& v) { return !v.is_array() && !v.is_object(); }

void write_value(const Json& v, int depth, std::string& out);

void newline_indent(int depth, std::string& out) {
  out += '\n';
  out.append(static_cast<std::size_t>(depth) * 2U, ' ');
}

void write_array(const Json& v, int depth, std::string& out) {
  bool all_scalars = true;
  for (std::size_t i = 0; i < v.size(); ++i) all_scalars = all_scalars && is_scalar(v.at(i));
  out += '[';
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) out += all_scalars ? ", " : ",";
    if (!all_scalars) newline_indent(depth + 1, out);
    write_value(v.at(i), depth + 1, out);
  }
  if (!all_scalars && v.size() > 0) newline_indent(depth, out);
  out += ']';
}

void write_object(const Json& v, int depth, std::string& out) {
  out += '{';
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) out += ',';
    newline_indent(depth + 1, out);
    out += json_quote(v.key_at(i));
    out += ": ";
    write_value(v.value_at(i), depth + 1, out);
  }
  if (v.size() > 0) newline_indent(depth, out);
  out += '}';
}

void write_value(const Json& v, int depth, std::string& out) {
  switch (v.type()) {
    case Json::Type::null: out += "null"; return;
    case Json::Type::boolean: out += v.as_bool() ? "true" : "false"; return;
    case Json::Type::real: out += json_number(v.as_double()); return;
    case Json::Type::integer: out += std::to_string(v.as_int()); return;
    case Json::Type::unsigned_integer: out += std::to_string(v.as_uint()); return;
    case Json::Type::string: out += json_quote(v.as_string()); return;
    case Json::Type::array: write_array(v, depth, out); return;
    case Json::Type::object: write_object(v, depth, out); return;
  }
}

}  // namespace

std::string json_quote(const std::string& text) {
  std::string out = "\"";
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8_sequence_length(text, i);
    if (length == 0) {
      out += "\\ufffd";
      ++i;
    } else if (length == 1) {
      append_escaped_byte(out, text[i++]);
    } else {
      out.append(text, i, length);
      i += length;
    }
  }
  out += '"';
  return out;
}

std::string json_number(double d) {
  if (!std::isfinite(d)) return "null";
  char buffer[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, d);
    if (std::strtod(buffer, nullptr) == d) break;
  }
  std::string text = buffer;
  if (text.find_first_of(".eE") == std::string::npos) text += ".0";
  return text;
}

std::string to_json(const Json& value) {
  std::string out;
  write_value(value, 0, out);
  out += '\n';
  return out;
}

// ---- reading ------------------------------------------------------------------------------

namespace {

constexpr int kMaxDepth = 512;

class Reader {
 public:
  explicit Reader(const std::string& text) : text_(text) {}

  bool document(Json& out, std::string& error) {
    skip_space();
    bool ok = value(out, 0);
    skip_space();
    if (ok && pos_ != text_.size()) ok = fail("trailing characters after the value");
    if (!ok) error = "offset " + std::to_string(pos_) + ": " + what_;
    return ok;
  }

 private:
  bool fail(const char* what) {
    if (what_.empty()) what_ = what;
    return false;
  }
  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[pos_]; }
  void skip_space() {
    while (!at_end() && (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r')) ++pos_;
  }
  bool literal(const char* word) {
    const std::size_t n = std::strlen(word);
    if (text_.compare(pos_, n, word) != 0) return fail("unexpected character");
    pos_ += n;
    return true;
  }

  bool value(Json& out, int depth) {
    if (depth > kMaxDepth) return fail("nesting too deep");
    switch (peek()) {
      case '{': return object(out, depth);
      case '[': return array(out, depth);
      case '"': {
        std::string s;
        if (!string(s)) return false;
        out = Json(std::move(s));
        return true;
      }
      case 't': out = Json(true); return literal("true");
      case 'f': out = Json(false); return literal("false");
      case 'n': out = Json(); return literal("null");
      default: return number(out);
    }
  }

  bool object(Json& out, int depth) {
    out = Json::object();
    ++pos_;
    skip_space();
    if (peek() == '}') return ++pos_, true;
    for (;;) {
      skip_space();
      std::string key;
      if (peek() != '"') return fail("expected a string key");
      if (!string(key)) return false;
      skip_space();
      if (peek() != ':') return fail("expected ':'");
      ++pos_;
      skip_space();
      Json member;
      if (!value(member, depth + 1)) return false;
      out.set(key, std::move(member));
      skip_space();
      if (peek() == '}') return ++pos_, true;
      if (peek() != ',') return fail("expected ',' or '}'");
      ++pos_;
    }
  }

  bool array(Json& out, int depth) {
    out = Json::array();
    ++pos_;
    skip_space();
    if (peek() == ']') return ++pos_, true;
    for (;;) {
      skip_space();
      Json item;
      if (!value(item, depth + 1)) return false;
      out.push(std::move(item));
      skip_space();
      if (peek() == ']') return ++pos_, true;
      if (peek() != ',') return fail("expected ',' or ']'");
      ++pos_;
    }
  }

  bool hex4(std::uint32_t& code) {
    if (pos_ + 4 > text_.size()) return fail("short \\u escape");
    code = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = text_[pos_++];
      const int digit = c >= '0' && c <= '9' ? c - '0'
                        : (c >= 'a' && c <= 'f' ? c - 'a' + 10 : (c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1));
      if (digit < 0) return fail("bad hex digit in \\u escape");
      code = code * 16U + static_cast<std::uint32_t>(digit);
    }
    return true;
  }

  static void append_utf8(std::uint32_t code, std::string& out) {
    const auto put = [&](std::uint32_t b) { out += static_cast<char>(static_cast<unsigned char>(b)); };
    if (code < 0x80U) {
      put(code);
    } else if (code < 0x800U) {
      put(0xC0U | (code >> 6U));
      put(0x80U | (code & 0x3FU));
    } else if (code < 0x10000U) {
      put(0xE0U | (code >> 12U));
      put(0x80U | ((code >> 6U) & 0x3FU));
      put(0x80U | (code & 0x3FU));
    } else {
      put(0xF0U | (code >> 18U));
      put(0x80U | ((code >> 12U) & 0x3FU));
      put(0x80U | ((code >> 6U) & 0x3FU));
      put(0x80U | (code & 0x3FU));
    }
  }

  bool unicode_escape(std::string& out) {
    std::uint32_t code = 0;
    if (!hex4(code)) return false;
    if (code >= 0xD800U && code <= 0xDBFFU) {
      std::uint32_t low = 0;
      if (text_.compare(pos_, 2, "\\u") != 0) return fail("unpaired surrogate");
      pos_ += 2;
      if (!hex4(low)) return false;
      if (low < 0xDC00U || low > 0xDFFFU) return fail("unpaired surrogate");
      code = 0x10000U + ((code - 0xD800U) << 10U) + (low - 0xDC00U);
    } else if (code >= 0xDC00U && code <= 0xDFFFU) {
      return fail("unpaired surrogate");
    }
    append_utf8(code, out);
    return true;
  }

  bool escape(std::string& out) {
    const char c = peek();
    ++pos_;
    switch (c) {
      case '"': out += '"'; return true;
      case '\\': out += '\\'; return true;
      case '/': out += '/'; return true;
      case 'b': out += '\b'; return true;
      case 'f': out += '\f'; return true;
      case 'n': out += '\n'; return true;
      case 'r': out += '\r'; return true;
      case 't': out += '\t'; return true;
      case 'u': return unicode_escape(out);
      default: return fail("bad escape");
    }
  }

  bool string(std::string& out) {
    ++pos_;  // opening quote
    for (;;) {
      if (at_end()) return fail("unterminated string");
      const char c = text_[pos_];
      if (c == '"') return ++pos_, true;
      if (static_cast<unsigned char>(c) < 0x20U) return fail("control character in a string");
      if (c == '\\') {
        ++pos_;
        if (!escape(out)) return false;
        continue;
      }
      const std::size_t length = utf8_sequence_length(text_, pos_);
      if (length == 0) return fail("invalid UTF-8 in a string");
      out.append(text_, pos_, length);
      pos_ += length;
    }
  }

  std::size_t digits() {
    const std::size_t start = pos_;
    while (peek() >= '0' && peek() <= '9') ++pos_;
    return pos_ - start;
  }

  bool number(Json& out) {
    const std::size_t start = pos_;
    if (peek() == '-') ++pos_;
    if (peek() == '0') {
      ++pos_;
    } else if (digits() == 0) {
      return fail("unexpected character");
    }
    bool integral = true;
    if (peek() == '.') {
      ++pos_;
      integral = false;
      if (digits() == 0) return fail("digits expected after '.'");
    }
    if (peek() == 'e' || peek() == 'E') {
      ++pos_;
      integral = false;
      if (peek() == '+' || peek() == '-') ++pos_;
      if (digits() == 0) return fail("digits expected in the exponent");
    }
    const std::string token = text_.substr(start, pos_ - start);
    errno = 0;
    if (integral && token[0] == '-') {
      const long long v = std::strtoll(token.c_str(), nullptr, 10);
      if (errno == 0) return out = Json(static_cast<std::int64_t>(v)), true;
    } else if (integral) {
      const unsigned long long v = std::strtoull(token.c_str(), nullptr, 10);
      if (errno == 0) return out = Json(static_cast<std::uint64_t>(v)), true;
    }
    out = Json(std::strtod(token.c_str(), nullptr));  // out of integer range: a real
    return true;
  }

  const std::string& text_;
  std::size_t pos_ = 0;
  std::string what_;
};

}  // namespace

bool parse_json(const std::string& text, Json& out, std::string& error) {
  Reader reader(text);
  return reader.document(out, error);
}

}  // namespace otl::report
