#pragma once
// Helpers of the otl::report tests: a temporary directory and a tiny XML well-formedness
// checker (balanced, properly nested tags; quoted attributes; no raw '<' or stray '&' in text).

#include <unistd.h>

#include <cstring>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "otl/report/metrics.hpp"

namespace otl::report::test {

/// The hand-computed case of the metric tests: truth car: 5 car, 1 pedestrian; truth
/// pedestrian: 2 car, 3 pedestrian; truth cyclist: 1 car, 1 pedestrian (cyclist is never
/// predicted).  Accuracy 8/13, F1 car 5/7, pedestrian 3/5, cyclist 0, macro-F1 46/105.
inline ConfusionMatrix hand_matrix() {
  ConfusionMatrix m(3);
  m.add(kCar, kCar, 5);
  m.add(kCar, kPedestrian);
  m.add(kPedestrian, kCar, 2);
  m.add(kPedestrian, kPedestrian, 3);
  m.add(kCyclist, kCar);
  m.add(kCyclist, kPedestrian);
  return m;
}

inline std::string temp_dir() {
  char pattern[] = "/tmp/otl_report_XXXXXX";
  const char* dir = mkdtemp(pattern);
  REQUIRE(dir != nullptr);
  return dir;
}

/// True when text[at..] starts an entity (&name; or &#digits;).
inline bool is_entity(const std::string& text, std::size_t at) {
  const std::size_t end = text.find(';', at);
  if (end == std::string::npos || end == at + 1 || end - at > 10) return false;
  for (std::size_t i = at + 1; i < end; ++i) {
    const char c = text[i];
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '#')) return false;
  }
  return true;
}

/// Checks one tag's inside ("name a=\"v\" b='w'"), returns its name.
inline bool tag_name_and_attributes(const std::string& inside, std::string& name, std::string& why) {
  std::size_t i = 0;
  while (i < inside.size() && inside[i] != ' ' && inside[i] != '\n' && inside[i] != '/') ++i;
  name = inside.substr(0, i);
  if (name.empty()) return why = "empty tag name", false;
  while (i < inside.size()) {
    if (inside[i] == ' ' || inside[i] == '\n' || inside[i] == '/') {
      ++i;
      continue;
    }
    const std::size_t eq = inside.find('=', i);
    if (eq == std::string::npos || eq + 1 >= inside.size()) return why = "attribute without value in <" + inside + ">", false;
    const char quote = inside[eq + 1];
    if (quote != '"' && quote != '\'') return why = "unquoted attribute in <" + inside + ">", false;
    const std::size_t close = inside.find(quote, eq + 2);
    if (close == std::string::npos) return why = "unterminated attribute in <" + inside + ">", false;
    const std::string value = inside.substr(eq + 2, close - eq - 2);
    for (std::size_t k = 0; k < value.size(); ++k) {
      if (value[k] == '<' || (value[k] == '&' && !is_entity(value, k))) return why = "raw < or & in an attribute", false;
    }
    i = close + 1;
  }
  return true;
}

/// Well-formed XML with exactly one root element named root.
inline bool is_well_formed_xml(const std::string& text, const std::string& root, std::string& why) {
  std::vector<std::string> open;
  int roots = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] == '&' && !is_entity(text, i)) return why = "stray & in text", false;
    if (text[i] != '<') {
      ++i;
      continue;
    }
    if (text.compare(i, 4, "<!--") == 0 || text.compare(i, 2, "<?") == 0) {
      const char* end_mark = text.compare(i, 4, "<!--") == 0 ? "-->" : "?>";
      const std::size_t end = text.find(end_mark, i);
      if (end == std::string::npos) return why = "unterminated comment or declaration", false;
      i = end + std::strlen(end_mark);
      continue;
    }
    const std::size_t end = text.find('>', i);
    if (end == std::string::npos) return why = "unterminated tag", false;
    std::string inside = text.substr(i + 1, end - i - 1);
    i = end + 1;
    if (!inside.empty() && inside[0] == '/') {
      if (open.empty() || open.back() != inside.substr(1)) return why = "unbalanced </" + inside.substr(1) + ">", false;
      open.pop_back();
      continue;
    }
    const bool self_closing = !inside.empty() && inside.back() == '/';
    std::string name;
    if (!tag_name_and_attributes(inside, name, why)) return false;
    if (open.empty()) {
      ++roots;
      if (name != root) return why = "root is <" + name + ">", false;
    }
    if (!self_closing) open.push_back(name);
  }
  if (!open.empty()) return why = "unclosed <" + open.back() + ">", false;
  if (roots != 1) return why = "want one root, got " + std::to_string(roots), false;
  return true;
}

}  // namespace otl::report::test
