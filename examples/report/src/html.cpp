#include "otl/report/html.hpp"

#include <sys/stat.h>

#include <cstdint>
#include <cstring>

#include "otl/posix/file.hpp"

namespace otl::report {

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

void HtmlReport::add_heading(const std::string& text) { body_ += "<h2>" + html_escape(text) + "</h2>\n"; }

void HtmlReport::add_paragraph(const std::string& text) { body_ += "<p>" + html_escape(text) + "</p>\n"; }

void HtmlReport::add_notice(const std::string& text) { body_ += "<p class=\"notice\">" + html_escape(text) + "</p>\n"; }

namespace {

/// The table's caption as a paragraph before its scroll box, so a long caption wraps at the
/// page's width instead of scrolling away with a wide table.
std::string caption_tag(const std::string& caption) {
  return caption.empty() ? std::string() : "<p class=\"caption\">" + html_escape(caption) + "</p>\n";
}

std::string cell(const char* tag, const std::string& text) {
  return std::string("<") + tag + ">" + html_escape(text) + "</" + tag + ">";
}

}  // namespace

void HtmlReport::add_key_values(const std::string& caption, const std::vector<std::pair<std::string, std::string>>& rows) {
  body_ += caption_tag(caption) + "<div class=\"scroll\"><table class=\"numbers\">\n";
  for (const auto& row : rows) body_ += "<tr>" + cell("th", row.first) + cell("td", row.second) + "</tr>\n";
  body_ += "</table></div>\n";
}

void HtmlReport::add_matrix(const std::string& caption, const std::string& corner,
                            const std::vector<std::string>& column_names, const std::vector<std::string>& row_names,
                            const std::vector<std::vector<std::string>>& cells) {
  body_ += caption_tag(caption) + "<div class=\"scroll\"><table class=\"matrix\">\n<tr>" + cell("th", corner);
  for (const std::string& name : column_names) body_ += cell("th", name);
  body_ += "</tr>\n";
  for (std::size_t r = 0; r < cells.size(); ++r) {
    body_ += "<tr>" + cell("th", r < row_names.size() ? row_names[r] : std::string());
    for (const std::string& value : cells[r]) body_ += cell("td", value);
    body_ += "</tr>\n";
  }
  body_ += "</table></div>\n";
}

void HtmlReport::add_links(const std::string& caption, const std::vector<Link>& links) {
  body_ += caption_tag(caption) + "<div class=\"scroll\"><table class=\"files\">\n"
           "<tr><th>file</th><th>size</th><th>what it holds</th></tr>\n";
  for (const Link& link : links) {
    const std::string href = html_escape(link.relative_path);
    body_ += "<tr><td><a href=\"" + href + "\">" + href + "</a></td>" + cell("td", link.size) +
             cell("td", link.description) + "</tr>\n";
  }
  body_ += "</table></div>\n";
}

void HtmlReport::add_image(const std::string& caption, const std::string& relative_path) {
  images_.push_back(relative_path);
  const std::string src = html_escape(relative_path);
  body_ += "<figure>\n<a href=\"" + src + "\"><img src=\"" + src + "\" alt=\"" + html_escape(caption) +
           "\"></a>\n<figcaption>" + html_escape(caption) + "</figcaption>\n</figure>\n";
}

std::string HtmlReport::html() const {
  const std::string title = html_escape(title_);
  const std::string subtitle = subtitle_.empty() ? std::string() : "<p class=\"subtitle\">" + html_escape(subtitle_) + "</p>\n";
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" + title +
         "</title>\n<style>\n"
         "body { font-family: sans-serif; margin: 1em; max-width: 1200px; }\n"
         ".scroll { overflow-x: auto; max-width: 100%; }\n"
         "table { border-collapse: collapse; margin: 1em 0; }\n"
         "th, td { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: right; }\n"
         "td { white-space: pre-line; }\n"
         "table.numbers td, table.files td { overflow-wrap: anywhere; }\n"
         "table.matrix td { white-space: nowrap; }\n"
         "table.files td, table.files th { text-align: left; }\n"
         "table.files td:nth-child(2) { white-space: nowrap; }\n"
         "th { background: #f0f0f0; }\np.caption { font-weight: bold; margin: 1em 0 0 0; }\n"
         ".scroll table { margin-top: 0.3em; }\n"
         "h1 { overflow-wrap: anywhere; }\n"
         "p { overflow-wrap: anywhere; }\n"
         ".subtitle { color: #555; margin-top: -0.5em; }\n"
         ".notice { border: 2px solid #c60; background: #fff3e0; padding: 0.5em; font-weight: bold; }\n"
         "figure { display: inline-block; margin: 0.5em 0.5em 0.5em 0; max-width: 100%; vertical-align: top; }\n"
         "img { max-width: 100%; height: auto; border: 1px solid #ccc; }\n"
         "</style>\n</head>\n<body>\n<h1>" +
         title + "</h1>\n" + subtitle + body_ + "</body>\n</html>\n";
}

// ---- checking -------------------------------------------------------------------------------

namespace {

std::string decode_entities(const std::string& text) {
  struct Entity {
    const char* name;
    char value;
  };
  const Entity entities[] = {{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&#39;", '\''}, {"&apos;", '\''}};
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    bool decoded = false;
    for (const Entity& e : entities) {
      const std::size_t n = std::strlen(e.name);
      if (text.compare(i, n, e.name) == 0) {
        out += e.value;
        i += n;
        decoded = true;
        break;
      }
    }
    if (!decoded) out += text[i++];
  }
  return out;
}

/// True for "http:", "data:", "mailto:" ...: a scheme is letters followed by ':' before any '/'.
bool has_scheme(const std::string& url) {
  const std::size_t colon = url.find(':');
  if (colon == std::string::npos || colon == 0) return false;
  for (std::size_t i = 0; i < colon; ++i) {
    const char c = url[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (i > 0 && ((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.'));
    if (!ok) return false;
  }
  return true;
}

bool is_local_reference(const std::string& url) {
  return !url.empty() && url[0] != '#' && url.compare(0, 2, "//") != 0 && !has_scheme(url);
}

char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

/// Position after `name=` (case-insensitive, preceded by whitespace) at or after from.
std::size_t find_attribute(const std::string& html, const char* name, std::size_t from) {
  const std::size_t n = std::strlen(name);
  for (std::size_t i = from; i + n + 1 < html.size(); ++i) {
    if (i == 0 || (html[i - 1] != ' ' && html[i - 1] != '\n' && html[i - 1] != '\t' && html[i - 1] != '\r')) continue;
    bool match = true;
    for (std::size_t k = 0; k < n && match; ++k) match = lower(html[i + k]) == name[k];
    std::size_t j = i + n;
    while (match && j < html.size() && html[j] == ' ') ++j;
    if (match && j < html.size() && html[j] == '=') return j + 1;
  }
  return std::string::npos;
}

/// The attribute value starting at pos (quoted or not); pos moves past it.
std::string attribute_value(const std::string& html, std::size_t& pos) {
  while (pos < html.size() && html[pos] == ' ') ++pos;
  if (pos >= html.size()) return std::string();
  const char quote = html[pos];
  std::size_t end = 0;
  if (quote == '"' || quote == '\'') {
    end = html.find(quote, pos + 1);
    if (end == std::string::npos) end = html.size();
    std::string value = html.substr(pos + 1, end - pos - 1);
    pos = end;
    return value;
  }
  end = html.find_first_of(" \t\r\n>", pos);
  if (end == std::string::npos) end = html.size();
  std::string value = html.substr(pos, end - pos);
  pos = end;
  return value;
}

}  // namespace

std::vector<std::string> referenced_files(const std::string& html) {
  std::vector<std::string> files;
  for (const char* name : {"src", "href"}) {
    std::size_t pos = 0;
    while ((pos = find_attribute(html, name, pos)) != std::string::npos) {
      std::string url = decode_entities(attribute_value(html, pos));
      if (!is_local_reference(url)) continue;
      url = url.substr(0, url.find_first_of("?#"));
      bool seen = false;
      for (const std::string& f : files) seen = seen || f == url;
      if (!seen && !url.empty()) files.push_back(url);
    }
  }
  return files;
}

std::vector<std::string> missing_references(const std::string& html_path) {
  std::vector<std::uint8_t> bytes;
  std::string error;
  if (!posix::read_file(html_path, bytes, error)) return {html_path};
  const std::string html(bytes.begin(), bytes.end());
  const std::size_t slash = html_path.rfind('/');
  const std::string dir = slash == std::string::npos ? std::string() : html_path.substr(0, slash + 1);
  std::vector<std::string> missing;
  for (const std::string& file : referenced_files(html)) {
    const std::string path = file[0] == '/' ? file : dir + file;
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) missing.push_back(file);
  }
  return missing;
}

}  // namespace otl::report
