#pragma once
// index.html for the replay: a title, numbers (key/value tables and small matrices),
// pictures (PNG/SVG by path relative to the HTML file) and links to files.  All text is
// escaped.  The page reads at 600 px: tables scroll inside their own box, long words
// (paths) wrap, pictures shrink to the width.  The check
// helpers read any HTML and list the files it references that do not exist, so a test can
// assert "the report's pictures exist".  Host code.

#include <string>
#include <utility>
#include <vector>

namespace otl::report {

/// Escapes & < > " ' for text and attribute values.
std::string html_escape(const std::string& text);

class HtmlReport {
 public:
  explicit HtmlReport(std::string title);

  /// A line under the title (e.g. the version and commit that wrote the page).
  void set_subtitle(const std::string& text) { subtitle_ = text; }
  void add_heading(const std::string& text);
  void add_paragraph(const std::string& text);
  /// A paragraph framed to stand out (a run that did not finish, a warning).
  void add_notice(const std::string& text);
  struct Link {
    std::string relative_path;  ///< also the link's text
    std::string description;
    std::string size;           ///< e.g. "12.3 kB"; may be empty
  };
  /// A table of links to files beside the page (path, size, what it holds).
  void add_links(const std::string& caption, const std::vector<Link>& links);
  /// A two-column table; the caption may be empty.
  void add_key_values(const std::string& caption, const std::vector<std::pair<std::string, std::string>>& rows);
  /// A matrix with row and column headers (cells[row][column]); corner is the top-left cell.
  void add_matrix(const std::string& caption, const std::string& corner, const std::vector<std::string>& column_names,
                  const std::vector<std::string>& row_names, const std::vector<std::vector<std::string>>& cells);
  /// A picture by path relative to the HTML file (PNG, SVG, ...), with a caption.
  void add_image(const std::string& caption, const std::string& relative_path);

  /// The whole document.
  std::string html() const;
  /// Every picture path given to add_image, in order.
  const std::vector<std::string>& images() const noexcept { return images_; }

 private:
  std::string title_;
  std::string subtitle_;
  std::string body_;
  std::vector<std::string> images_;
};

/// The local files an HTML text references through src="..." and href="..." (entities
/// decoded; URLs with a scheme, "//host", "#fragment", "data:" and "mailto:" left out;
/// "?query" and "#fragment" suffixes cut).
std::vector<std::string> referenced_files(const std::string& html);

/// Reads html_path and returns the referenced files (relative to its directory, or
/// absolute) that do not exist as regular files.  A missing or unreadable html_path gives
/// one entry: html_path itself.
std::vector<std::string> missing_references(const std::string& html_path);

}  // namespace otl::report
