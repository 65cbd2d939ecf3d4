#include "libsvm.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace otl::cli {
namespace {

/// One sample line (without its line break) appended to out; false with what is wrong.
bool parse_line(std::string_view line, std::uint32_t classes, Dataset& out, std::vector<float>& x, std::string& what) {
  // strtol / strtof need a terminated string: the line up to its comment, copied once.
  const std::string text(line.substr(0, line.find('#')));
  const char* at = text.c_str();
  char* end = nullptr;
  const long label = std::strtol(at, &end, 10);
  if (end == at || (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\r') || label < 0 ||
      label >= static_cast<long>(classes)) {
    what = "label must be an integer in 0.." + std::to_string(classes - 1);
    return false;
  }
  x.assign(out.num_features, 0.0F);
  at = end;
  while (true) {
    while (*at == ' ' || *at == '\t' || *at == '\r') ++at;
    if (*at == '\0') break;
    const char* token = at;
    while (*at != '\0' && *at != ' ' && *at != '\t' && *at != '\r') ++at;
    const std::string item(token, static_cast<std::size_t>(at - token));
    const std::size_t colon = item.find(':');
    const long index = colon == std::string::npos ? 0 : std::strtol(item.c_str(), &end, 10);
    if (colon == std::string::npos || end != item.c_str() + colon || index < 1 ||
        index > static_cast<long>(out.num_features)) {
      what = "bad feature '" + item + "' (want idx:value with idx in 1.." + std::to_string(out.num_features) + ")";
      return false;
    }
    const char* value_text = item.c_str() + colon + 1;
    const float value = std::strtof(value_text, &end);
    if (end == value_text || *end != '\0' || !std::isfinite(value)) {
      what = "bad value in '" + item + "'";
      return false;
    }
    x[static_cast<std::size_t>(index - 1)] = value;
  }
  out.rows.insert(out.rows.end(), x.begin(), x.end());
  out.labels.push_back(static_cast<std::uint32_t>(label));
  return true;
}

}  // namespace

bool parse_libsvm(std::string_view text, const std::string& name, std::uint32_t features, std::uint32_t classes,
                  Dataset& out, std::string& error) {
  out = Dataset{};
  out.num_features = features;
  std::vector<float> x;
  std::size_t number = 0;
  while (!text.empty()) {
    const std::size_t newline = text.find('\n');
    const std::string_view line = text.substr(0, newline);
    text = newline == std::string_view::npos ? std::string_view() : text.substr(newline + 1);
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string_view::npos || line[0] == '#') continue;
    if (line.find('\0') != std::string_view::npos) {
      error = name + ":" + std::to_string(number) + ": a NUL byte (not a text file?)";
      return false;
    }
    std::string what;
    if (!parse_line(line, classes, out, x, what)) {
      error = name + ":" + std::to_string(number) + ": " + what;
      return false;
    }
  }
  if (out.size() == 0) {
    error = name + ": no samples";
    return false;
  }
  return true;
}

std::string to_libsvm(const Dataset& d) {
  std::string text;
  char buffer[64];
  for (std::size_t i = 0; i < d.size(); ++i) {
    text += std::to_string(d.labels[i]);
    for (std::uint32_t f = 0; f < d.num_features; ++f) {
      std::snprintf(buffer, sizeof buffer, " %u:%.6f", f + 1, static_cast<double>(d.row(i)[f]));
      text += buffer;
    }
    text += '\n';
  }
  return text;
}

}  // namespace otl::cli
