#pragma once
// Line and token helpers shared by the text readers (private to otl_kitti).
// Every helper accepts CRLF line ends, trailing spaces and hostile bytes.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "otl/kitti/error.hpp"

namespace otl::kitti::detail {

struct TextLine {
  std::size_t number = 0;  ///< 1-based
  std::string_view text;   ///< without line end and surrounding blanks; never empty
};

/// The non-blank lines of text, with their 1-based numbers.
std::vector<TextLine> non_blank_lines(std::string_view text);
/// Tokens separated by blanks (space, tab, CR, vertical tab, form feed).
std::vector<std::string_view> split_blanks(std::string_view line);
/// Fields separated by sep, each trimmed of blanks (empty fields kept).
std::vector<std::string_view> split_fields(std::string_view line, char sep);
/// text without leading and trailing blanks.
std::string_view trim(std::string_view text);

/// Whole-token numbers; false for trailing garbage, out-of-range and non-finite values.
bool parse_number(std::string_view token, double& out);
bool parse_number(std::string_view token, float& out);
bool parse_number(std::string_view token, int& out);

/// token for an error message: quoted, non-printable bytes escaped, long tokens cut.
std::string quoted(std::string_view token);

/// Whole file as text; Error "path: reason" when it cannot be read.
Expected<std::string> read_text_file(const std::string& path);

/// Reads path and hands its text to parse(text, path).
template <class Parse>
auto read_and_parse(const std::string& path, Parse parse) -> decltype(parse(std::string_view(), path)) {
  auto text = read_text_file(path);
  if (!text) return text.error();
  return parse(text.value(), path);
}

/// Reads the columns of one line in order, naming the column in its error:
/// "path:line: column 5 (x1): 'abc' is not a finite number".
class ColumnReader {
 public:
  ColumnReader(const std::string& path, std::size_t line, std::vector<std::string_view> columns)
      : path_(path), line_(line), columns_(std::move(columns)) {}

  std::size_t size() const noexcept { return columns_.size(); }
  std::size_t position() const noexcept { return next_; }
  /// The next column as text (empty when none is left: check size() first).
  std::string_view next_text();
  /// Column i as text (empty when i >= size()), without moving the reader.
  std::string_view text_at(std::size_t i) const noexcept { return i < columns_.size() ? columns_[i] : std::string_view(); }
  template <class Number>
  bool next(Number& out, const char* name) {
    const std::size_t column = next_;
    if (!parse_number(next_text(), out)) return fail_number(column, name);
    return true;
  }
  /// Reads count numbers into out[0..count).
  template <class Number>
  bool next_n(Number* out, std::size_t count, const char* name) {
    for (std::size_t i = 0; i < count; ++i) {
      if (!next(out[i], name)) return false;
    }
    return true;
  }
  Error error(const std::string& what) const { return error_at(path_, line_, what); }
  const Error& last_error() const noexcept { return error_; }

 private:
  bool fail_number(std::size_t column, const char* name);

  const std::string& path_;
  std::size_t line_;
  std::vector<std::string_view> columns_;
  std::size_t next_ = 0;
  Error error_;
};

}  // namespace otl::kitti::detail
