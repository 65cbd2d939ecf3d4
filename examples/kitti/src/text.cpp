#include "text.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <system_error>

#include "otl/posix/file.hpp"

namespace otl::kitti::detail {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

template <class Number>
bool parse_whole(std::string_view token, Number& out) {
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (*first == '+') ++first;  // from_chars rejects a leading '+', KITTI writers may emit one
  Number value{};
  const auto [end, error] = std::from_chars(first, last, value);
  if (error != std::errc() || end != last) return false;
  out = value;
  return true;
}

}  // namespace

std::string_view trim(std::string_view text) {
  std::size_t begin = 0;
  std::size_t end = text.size();
  while (begin < end && is_blank(text[begin])) ++begin;
  while (end > begin && is_blank(text[end - 1])) --end;
  return text.substr(begin, end - begin);
}

std::vector<TextLine> non_blank_lines(std::string_view text) {
  std::vector<TextLine> lines;
  std::size_t number = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    ++number;
    const std::string_view line = trim(text.substr(start, end - start));
    if (!line.empty()) lines.push_back(TextLine{number, line});
    start = end + 1;
  }
  return lines;
}

std::vector<std::string_view> split_blanks(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t begin = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > begin) tokens.push_back(line.substr(begin, i - begin));
  }
  return tokens;
}

std::vector<std::string_view> split_fields(std::string_view line, char sep) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(sep, start);
    if (end == std::string_view::npos) {
      fields.push_back(trim(line.substr(start)));
      return fields;
    }
    fields.push_back(trim(line.substr(start, end - start)));
    start = end + 1;
  }
}

bool parse_number(std::string_view token, double& out) { return parse_whole(token, out) && std::isfinite(out); }
bool parse_number(std::string_view token, float& out) { return parse_whole(token, out) && std::isfinite(out); }
bool parse_number(std::string_view token, int& out) { return parse_whole(token, out); }

std::string quoted(std::string_view token) {
  constexpr std::size_t kMaxShown = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < kMaxShown; ++i) {
    const auto byte = static_cast<unsigned char>(token[i]);
    if (byte >= 0x20 && byte < 0x7f) {
      out += static_cast<char>(byte);
    } else {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[byte >> 4U];
      out += kHex[byte & 0xFU];
    }
  }
  if (token.size() > kMaxShown) out += "...";
  out += "'";
  return out;
}

Expected<std::string> read_text_file(const std::string& path) {
  std::vector<std::uint8_t> bytes;
  std::string reason;
  if (!otl::posix::read_file(path, bytes, reason)) return Error{reason};
  return std::string(bytes.begin(), bytes.end());
}

std::string_view ColumnReader::next_text() {
  if (next_ >= columns_.size()) return {};
  return columns_[next_++];
}

bool ColumnReader::fail_number(std::size_t column, const char* name) {
  std::string what = "column " + std::to_string(column + 1) + " (" + name + "): ";
  if (column >= columns_.size()) {
    what += "missing";
  } else {
    what += quoted(columns_[column]) + " is not a finite number";
  }
  error_ = error(what);
  return false;
}

}  // namespace otl::kitti::detail
